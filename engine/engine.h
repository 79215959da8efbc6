// cellwatch's public façade: one surveillance cycle per call, as in DESIGN.md's table —
//   A  every sensor's depth image → shadow hulls (per sensor, in parallel) → fused objects,
//   B  the robot's virtual depth images at q_now → known volumes,
//   C  safety zones (inflated links at q_now and the lookahead) against the fused objects,
//   out  minimum distance, first collision, velocity limit.
// No third-party type appears here (Embree, qhull, libccd and TBB stay behind the pimpl).
// Construction validates everything and throws ConfigError; process() never throws and, once
// warmed up, reuses its buffers (see README "Allocation" for what is measured).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/camera_integrity.h"
#include "engine/collision_check.h"
#include "engine/cycle_report.h"
#include "engine/fragment_groups.h"
#include "engine/fusion.h"
#include "engine/sensor_stage.h"
#include "engine/velocity_limit.h"
#include "kernels/aabb.h"
#include "kernels/pose.h"
#include "sensors/sensor.h"
#include "sensors/shape.h"

namespace cellwatch {

class RobotModel;

// A static object of the cell whose geometry is known (a conveyor, a table, a fence): like the
// robot, it is rendered into the virtual depth images and suppressed as a known volume, so it and
// the space it hides from the sensors are not obstacles (paper, step B). It is not checked for
// collisions with the robot.
struct KnownObject {
  std::string name;
  Shape shape;
  Pose X_WO;  // world pose of the shape's frame (its centre)
};

struct EngineConfig {
  std::vector<Sensor::Config> sensors;
  // Per sensor (same order); a single entry applies to every sensor.
  std::vector<SensorStage::Config> sensor_stages{SensorStage::Config{}};
  Aabb clip_box;  // metres, world frame; S = clip box ∩ every sensor's frustum

  // The robot (optional: without one there are no known volumes and no safety zones).
  // The known margins (per sensor, SensorStage::Config) must stay below safety_margin over the
  // clip box, so that nothing can approach the robot inside a known volume unseen.
  std::shared_ptr<const RobotModel> robot;
  Pose X_WB;                   // robot base in the world
  double safety_margin = 0.1;  // m added around every link for the safety zones
  bool static_link_zones = false;  // zones also for links no joint moves (SafetyZoneOptions)
  // Zones over the whole motion from q_now through the lookahead (SafetyZoneGenerator::
  // generate_swept): between two samples a fast link moves centimetres. false: zones at the
  // samples only (the paper's; a thin obstacle between two samples is not checked).
  bool swept_zones = true;
  double sweep_tolerance = 0.01;  // m: swept zones are built from links inflated by safety_margin + this
  // A known volume (the intersection of a known body's shadows over the sensors) also holds the
  // space hidden behind that body from every sensor — where an unknown object could stand unseen.
  // Known volumes therefore explain only space within known_extent of a known body (the box
  // around a robot link at q_now or a known object, grown by known_extent): hidden space farther
  // away stays an obstacle. +inf gives the paper's unbounded known volumes. Must exceed
  // safety_margin, or the robot's own unexplained shadow would touch its zones.
  double known_extent = 0.3;
  std::vector<KnownObject> known_objects;

  double max_frame_age = 0.1;  // s: frames older (or newer) than the cycle time by more are stale
  // Per sensor and cycle: moved, covered or blinded cameras, and joint states the robot's
  // pixels contradict (CameraIntegrity; margins from each sensor's stage settings).
  CameraIntegrity::Config integrity;
  // Per sensor (same order; one entry applies to every sensor; empty: each sensor's noise
  // margin): the static reference's tolerance in the moved test, metres + per metre of range.
  // Apart from the noise margin because integrity compares the raw frames, and the shift
  // thresholds hold only at the tolerance they were measured at: a 2-sigma noise margin made it
  // 1 sigma of the raw noise, half the pixels' costs saturated and the unshifted fit led the best
  // shift by only 3.4 standard deviations of its noise, a false `camera_moved` in 1500 cycles.
  struct ReferenceTolerance {
    double margin = 0, margin_per_m = 0;
  };
  std::vector<ReferenceTolerance> integrity_tolerance;
  int threads = 0;             // worker threads for the per-sensor stage; 0: all cores

  // fusion.max_clips is the whole cycle's work budget (WorkBudget: fusion, fragment groups, the
  // known space's tests and the distance stage share it; fusion spends at most all but
  // fusion.later_share of it).
  Fusion::Config fusion;
  // The voxel layer (VoxelOccupancy): edge length in metres, 0 turns it off. Fusion prunes with
  // it and tightens its covers; the report's self-check counts fused vertices outside it.
  double voxel_size = 0.05;
  // Fragment control after fusion: pieces of one unknown object that differ only in their known
  // members are fused as one (FragmentGroups; conservative, the robot stays recognised).
  FragmentGroups::Config fragment_groups;
  VelocityLimit::Config velocity;
  // Metres by which a point may lie outside the known space and still count as explained: known
  // volumes and the robot's own fused pieces share faces, so exact containment fails by rounding.
  double known_tolerance = 1e-6;
  // Fill CycleReport::known_volumes (per known body, the intersection of its virtual hulls over
  // the sensors) for pictures and dumps; the cycle itself never enumerates them.
  bool report_known_volumes = false;
};

// One sensor's frame: depth in the sensor's convention (metres, NaN or 0 invalid), row-major,
// the sensor's resolution. An empty span means the frame is missing.
struct SensorFrame {
  std::span<const float> depth;
  double timestamp = 0;  // s, same clock as CycleInput::time
};

struct CycleInput {
  double time = 0;                         // s
  std::span<const SensorFrame> frames;     // one per sensor, in configuration order
  std::span<const double> q_now;           // the robot's joint values now (robot dof)
  std::span<const double> lookahead;       // K future configurations, flat: K x dof values
};

class Engine {
 public:
  explicit Engine(EngineConfig config);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // One cycle. The report (and the geometry it points to) stays valid until the next call.
  const CycleReport& process(const CycleInput& input);

  const EngineConfig& config() const;
  // The sensors as the engine watches them: a pooled one (SensorStage::Config::pool) at its
  // pooled resolution, which is the resolution of labels(), near_depth() and pooled_depth().
  // Frames are given at the configured resolution (config().sensors).
  std::span<const Sensor> sensors() const;
  int pool(int sensor) const;  // k of the sensor's blocks (1: watched as delivered)
  const ConvexPolytope& surveilled_space() const;
  const Aabb& surveilled_bounds() const;
  // The last cycle's per-sensor intermediate results (for pictures and analysis): the real pass's
  // segment labels (label l is hull l - 1), its shadow hulls, and the known (virtual) hulls.
  std::span<const std::int32_t> labels(int sensor) const;
  std::span<const ShadowHull> hulls(int sensor) const;
  std::span<const ShadowHull> known_hulls(int sensor) const;
  std::span<const float> near_depth(int sensor) const;
  // A pooled sensor's last frame as watched (filtered, then pooled: SensorStage::Config::pool);
  // empty for a sensor watched as delivered (its frame is the caller's).
  std::span<const float> pooled_depth(int sensor) const;
  // Whether the last cycle's known bodies explain the point (it lies in K ∩ N, README "What can
  // hide behind the robot"): hidden from every sensor by known bodies, near one of them.
  bool explained(const Vec3& p_W) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cellwatch
