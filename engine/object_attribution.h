// Why a fused object exists, in terms of the pixels behind it: for each sensor of its tuple, the
// segment it came from, what kind of segment that is and where in the image it lies. The engine
// fills this for the colliding and the closest object of every cycle (CycleReport::collision_explain,
// closest_explain), so a stop can be explained from the report alone ("c0's segment 4: 1,975
// pixels without a reading, beyond the range"). One pass over each sensor's label image per cycle;
// no allocation once the output has its capacity.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/fused_object.h"
#include "engine/shadow_hull.h"
#include "sensors/sensor.h"

namespace cellwatch {

// What a segment is, by its pixels. Hidden segments (rays occupied from where they enter the box)
// take the cause most of their pixels show in the frame.
enum class SegmentKind : std::uint8_t {
  surface,          // measured surface inside the box
  boundary_band,    // measured surface, most of it within the noise band of the clip box's far side
  near_known,       // measured surface touching a known body's pixels, most of it on the body's
                    // virtual image and nearer than it by less than a depth jump: the body's own
                    // pixels measured too near to be recognised (a robot-adjacent leftover)
  object_at_known,  // measured surface touching a known body's pixels, most of it off the body's
                    // image or well in front of it: an object in front of or beside the body
                    // (what it and the body hide from the sensors, none may see)
  known,            // a known body's pixels (robot link or known object)
  no_reading,       // hidden: invalid pixels (NaN, 0, inf: dropout, no return)
  beyond_range,     // hidden: readings beyond the sensor's max range
  nearer_than_min,  // hidden: readings nearer than the sensor's min range
  in_front_of_box,  // hidden: a valid surface in front of the clip box (an occluder outside it)
  not_intersected,  // a cover: fusion did not intersect this sensor (tuple entry -1)
};
const char* to_string(SegmentKind kind);
bool is_hidden(SegmentKind kind);  // one of the no-reading kinds or in front of the box

struct SegmentExplanation {
  int sensor = -1;
  int segment = -1;  // index in the sensor's hull list (-1: not intersected)
  SegmentKind kind = SegmentKind::not_intersected;
  int pixels = 0;    // pixels of the segment (after footprint dilation)
  // The segment's pixels by what the frame shows there (dilated-in pixels count by their own value).
  // beyond_box: readings that saw through the box, taken in by the footprint dilation.
  int surface = 0, boundary = 0, beyond_box = 0, no_reading = 0, beyond_range = 0, nearer_than_min = 0, in_front = 0;
  int u_min = 0, v_min = 0, u_max = -1, v_max = -1;  // pixel box (inclusive); empty when u_max < u_min
  bool at_border = false;  // the segment touches the image border
  // A measured segment: its 4-adjacent pairs with known pixels; its pixels on a known body's virtual
  // image; and how many of those are nearer than the body's image by at most a depth jump.
  int known_contacts = 0, on_known = 0, unmatched = 0;
};

// The kind of a hidden segment: the most frequent cause among its pixels (the others are measured
// neighbours the footprint dilation took in).
SegmentKind hidden_kind(const SegmentExplanation& segment);

class ObjectAttribution {
 public:
  struct Config {
    // A surface pixel counts as in the boundary band when its occupied interval along the ray is
    // shorter than this many noise margins: its reading lies within the noise of the box's far side.
    double band_margins = 2.0;
    // A measured pixel on a known body's virtual image and nearer than it by at most this (metres:
    // the segmentation's default depth jump) may be the body's own, measured too near (noise,
    // calibration); one farther in front of it is something else.
    double unmatched_jump = 0.1;
  };
  // One sensor's last real pass.
  struct SensorView {
    const Sensor* sensor = nullptr;
    std::span<const float> depth;             // the frame as delivered
    std::span<const std::int32_t> labels;     // hull h has label h + 1
    std::span<const ShadowHull> hulls;
    std::span<const std::uint8_t> classes;    // PixelClass per pixel, before dilation
    std::span<const float> t_near, t_far;     // occupied interval per pixel, before dilation
    std::span<const float> near;              // near depth after dilation (0: hidden ray)
    float noise_margin = 0, noise_margin_per_m = 0;
    // The known bodies' virtual near depths the pixels were matched against (inf: no body there;
    // empty: no known bodies).
    std::span<const float> virtual_near;
  };

  ObjectAttribution() = default;
  explicit ObjectAttribution(const Config& config) : config_(config) {}

  // Fills `out` with one entry per sensor for `object` (cleared first).
  void explain(const FusedObject& object, std::span<const SensorView> views, std::vector<SegmentExplanation>& out) const;

 private:
  Config config_;
};

}  // namespace cellwatch
