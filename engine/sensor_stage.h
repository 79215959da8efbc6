// Steps A1–A3 (and their twin for the known objects, step B) for one sensor: depth image → shadow
// hulls. Two passes share the sensor's precomputed geometry (ray/box clip, corner rays):
//  - the virtual pass turns the robot's virtual depth image (already pulled towards the sensor by
//    known_margin) into one segment per link and its hulls: the per-sensor pieces of the known
//    volumes;
//  - the real pass filters the measured image, classifies every pixel's ray inside the clip box
//    (kernels/shadow_interval.h), splits off the robot: a real pixel takes link L as its segment key
//    when the virtual image shows L there and the real occupied interval starts no nearer than the
//    virtual one, so its shadow lies inside L's virtual shadow (the robot's own fused pieces then
//    fall inside the known volumes). Hidden rays (invalid pixels, occluders in front of the box)
//    form segments of their own. Segments → one shadow hull each.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/shadow_hull.h"
#include "engine/shadow_hull_builder.h"
#include "kernels/depth_filters.h"
#include "kernels/reusable_list.h"
#include "kernels/segment_labels.h"
#include "kernels/shadow_interval.h"
#include "sensors/sensor.h"

namespace cellwatch {

class SensorStage {
 public:
  struct Config {
    float noise_margin = 0.03f;  // metres the measured range is pulled towards the sensor
    bool reject_flying_pixels = false;
    FlyingPixelConfig flying_pixels;
    bool mean_filter = false;
    DepthMeanConfig mean;
    // Morphological 3x3 open of the real mask (the paper's choice against speckle). It removes
    // structures thinner than 3 pixels — including real thin objects — so it is off by default.
    bool open_mask = false;
    Labeller::Config segmentation{.jump_abs = 0.1f, .jump_rel = 0.02f};
    bool invalid_is_empty = false;  // UNSAFE: see ShadowConfig
    ShadowHullBuilder::Config hull;
  };

  enum class Status { ok, frame_size, hull_failed };

  struct Input {
    std::span<const float> depth;             // real image, the sensor's resolution
    std::span<const float> virtual_depth;     // robot's virtual image; empty: no known objects
    std::span<const std::int32_t> virtual_links;  // link per virtual pixel (-1: none)
  };
  struct Output {
    ReusableList<ShadowHull> hulls;          // from the real image
    ReusableList<ShadowHull> known_hulls;    // from the virtual image, one or more per link
    int hidden_pixels = 0;                   // real pixels whose whole in-box ray is occupied
    int robot_pixels = 0;                    // real pixels attributed to a robot link
  };

  SensorStage(const Sensor& sensor, int sensor_index, const Aabb& clip_box, const Config& config);

  Status run(const Input& input, Output& out);

  const Sensor& sensor() const { return sensor_; }
  // The last real pass's intermediate images (for pictures and tests).
  const ShadowIntervals& intervals() const { return real_; }
  std::span<const std::int32_t> labels() const { return labels_; }

 private:
  // Segments `intervals` split by `key` and builds one hull per segment into `hulls`.
  Status segment_and_hull(const ShadowIntervals& intervals, std::span<const std::uint8_t> mask,
                          std::span<const std::int32_t> key, ReusableList<ShadowHull>& hulls);

  const Sensor& sensor_;
  int index_;
  Config config_;
  ImageShape shape_;
  RayBoxClip clip_;  // the rays' [t_in, t_out] in the box: fixed for a static sensor
  ShadowConfig real_shadow_, virtual_shadow_;
  ShadowHullBuilder builder_;
  Labeller labeller_;

  std::vector<float> filtered_a_, filtered_b_;
  ShadowIntervals real_, virtual_;
  std::vector<std::uint8_t> mask_, opened_, filtered_mask_;
  std::vector<std::int32_t> key_, labels_;
};

}  // namespace cellwatch
