// One cycle's answer. Filled in place by Engine::process (its vectors keep their capacity, so a
// warmed-up engine does not allocate for it). Geometry views stay valid until the next cycle.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/fused_object.h"
#include "engine/work_budget.h"
#include "engine/object_attribution.h"
#include "kernels/convex_polytope.h"
#include "kernels/vec3.h"

namespace cellwatch {

// Why a cycle is unsafe; `none` when it is safe.
enum class UnsafeReason {
  none,
  collision,           // a lookahead configuration's zone meets an unexplained obstacle
  frame_missing,       // a sensor delivered no frame
  frame_stale,         // a frame is older (or newer) than the cycle by more than max_frame_age
  frame_size,          // a frame's size differs from its sensor's resolution
  joint_state,         // q_now or a lookahead configuration has the wrong size or is not finite
  hull_failed,         // a convex hull failed
  distance_failed,     // a GJK distance did not converge
  camera_blinded,      // a sensor's frame is mostly invalid or at minimum range (covered, blinded)
  camera_moved,        // a sensor no longer sees the static cell where it was commissioned (latched)
  robot_mismatch,      // a sensor sees through a known body: the joint state (or its pose) is wrong
};
const char* to_string(UnsafeReason reason);

// Wall-clock milliseconds of the cycle's steps, in cycle order; they add up to `total` (up to the
// few microseconds between the steps). Each counts wall time, not CPU time. Per sensor, the
// virtual image, camera integrity, the sensor stage and the voxel marks run in one parallel
// section (one task per sensor); `virtual_images`, `integrity` and `sensors` are that section's
// wall time split in the shares of the three parts' thread time summed over the sensors. The
// safety zones are generated in a task beside the steps after the section (integrity verdicts,
// known space, fusion) and joined before `distance`: their time is hidden in those steps' wall
// time, and `zones` holds only what the cycle spent on them on its own path.
struct StageTimes {
  double zones = 0;           // input checks, the robot's pose (scene and known bodies), and the
                              // wait for the zone task at its join (0 when it finished first)
  double virtual_images = 0;  // share of the per-sensor section: virtual depth images of the known bodies
  double integrity = 0;       // share of the per-sensor section: camera integrity
  double sensors = 0;         // share of the per-sensor section: the sensor stage and the voxel marks
  double known = 0;           // the space the known bodies explain (and the reported known volumes)
  double fusion = 0;          // fusion, fragment groups, the voxel self-check
  double distance = 0;        // distance and collision check
  double explain = 0;         // the report's explanation of the colliding and the closest object
  double velocity = 0;        // the speed limit
  double total = 0;

  // The steps with their report names: one list for the JSON report, summaries and benches.
  struct Step {
    const char* name;
    double StageTimes::*ms;
  };
  static constexpr Step steps[] = {{"zones", &StageTimes::zones},       {"virtual", &StageTimes::virtual_images},
                                   {"integrity", &StageTimes::integrity}, {"sensors", &StageTimes::sensors},
                                   {"known", &StageTimes::known},       {"fusion", &StageTimes::fusion},
                                   {"distance", &StageTimes::distance}, {"explain", &StageTimes::explain},
                                   {"velocity", &StageTimes::velocity}};
};

struct CycleReport {
  long frame = 0;
  double time = 0;
  bool safe = false;
  UnsafeReason reason = UnsafeReason::none;
  std::string reason_text;  // human-readable, names the sensor/zone/object; empty when safe
  int reason_sensor = -1;   // the sensor a frame problem came from

  double min_distance = 0;  // metres between safety zones and unexplained obstacles; +inf: none
  int closest_zone = -1, closest_object = -1;
  Vec3 closest_point_zone, closest_point_object;

  bool collision = false;
  int collision_config = -1, collision_zone = -1, collision_object = -1;
  int collision_link = -1;  // the robot link of collision_zone
  // Why the colliding and the closest object exist: per sensor, the segment of its tuple, its
  // kind, pixel counts by cause and pixel box (ObjectAttribution). Empty when there is none.
  std::vector<SegmentExplanation> collision_explain, closest_explain;

  double velocity_scale = 0;  // the applied limit, fraction of max speed
  double log_scale = 0;       // the paper's logarithmic map (after its rate limit)
  double ssm_speed_mps = 0;   // ISO/TS 15066 speed and separation monitoring

  std::vector<int> segments;  // per sensor: shadow hulls built from the real image
  std::vector<int> hidden_pixels;  // per sensor: pixels whose whole in-box ray is occupied (unknown)
  std::vector<int> robot_pixels;   // per sensor: real pixels recognised as known bodies
  std::vector<int> speck_pixels;   // per sensor: pixels removed as specks or joined to known bodies
  // Per sensor, CameraIntegrity's shift gain (> 0: a shifted reference fits better; NaN while
  // learning): how close the camera is to the moved verdict.
  std::vector<double> camera_shift;
  int fused = 0;              // fused objects (pseudo-objects included)
  int robot_pieces = 0;       // fused objects wholly inside a known volume (the robot itself)
  int known = 0;              // known volumes
  int zones = 0;
  // Fusion's bounded work (Fusion::Config::max_clips): clip operations spent, and fused objects
  // that are covers (partial tuples emitted unrefined when the budget ran out; all-known ones
  // counted apart, as they may make the robot's own shadow an obstacle).
  int fusion_clips = 0, fusion_covers = 0, fusion_known_covers = 0;
  std::vector<int> fusion_tried, fusion_survived;  // per level of the search: intersections taken, non-empty
  int fusion_voxel_pruned = 0;  // partial tuples the voxel layer dropped
  int fusion_body_boxed = 0;    // all-known partial tuples dropped before or during their intersection, inside a grown body box
  int fusion_grouped = 0;       // fused pieces merged into a group's superset (FragmentGroups)
  // The cycle's work budget (WorkBudget, engine key max_clips): geometric operations spent by
  // fusion, fragment groups, the known space's tests and the distance stage together, and the
  // conservative fallbacks taken where the budget could not pay.
  int work_spent = 0;
  WorkBudget::Fallbacks fallbacks;
  // The voxel layer: voxels marked by every sensor, and (self-check, should be 0) fused objects
  // other than covers with a vertex in a voxel not marked by every sensor.
  long voxels_marked = 0;
  int voxel_misses = 0;
  StageTimes stage_ms;

  std::span<const FusedObject> fused_objects;
  std::span<const unsigned char> robot_piece;  // per fused object: wholly inside a known volume
  std::span<const FusedObject> known_volumes;
  std::span<const ConvexPolytope> safety_zones;
};

}  // namespace cellwatch
