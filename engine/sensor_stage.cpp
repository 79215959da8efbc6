#include "engine/sensor_stage.h"

#include <limits>

#include "kernels/mask_morphology.h"

namespace cellwatch {

namespace {
// Segment keys besides link ids: measured unknown surface, and hidden rays.
constexpr std::int32_t kUnknownKey = -1;
constexpr std::int32_t kHiddenKey = -2;
constexpr auto kEmpty = static_cast<std::uint8_t>(PixelClass::kEmpty);
constexpr auto kHidden = static_cast<std::uint8_t>(PixelClass::kHidden);
}  // namespace

SensorStage::SensorStage(const Sensor& sensor, int sensor_index, const Aabb& clip_box, const Config& config)
    : sensor_(sensor),
      index_(sensor_index),
      config_(config),
      shape_{sensor.width(), sensor.height()},
      builder_(sensor, clip_box, config.hull),
      labeller_(config.segmentation) {
  const RayGrid& rays = sensor.center_rays();
  const PixelRays pixel_rays{rays.x_W, rays.y_W, rays.z_W, rays.range_factor};
  clip_rays_to_box(pixel_rays, sensor.origin_W(), clip_box, clip_);
  real_shadow_ = ShadowConfig{.noise_margin = config.noise_margin,
                              .min_range = static_cast<float>(sensor.min_range()),
                              .max_range = static_cast<float>(sensor.max_range()),
                              .invalid_is_empty = config.invalid_is_empty};
  // Virtual images: no noise, nothing hidden where the robot is absent, and a pulled depth may
  // fall below the sensor's minimum range without becoming invalid.
  virtual_shadow_ = ShadowConfig{.noise_margin = 0,
                                 .min_range = 0,
                                 .max_range = std::numeric_limits<float>::infinity(),
                                 .invalid_is_empty = true};
}

SensorStage::Status SensorStage::run(const Input& in, Output& out) {
  out.hulls.clear();
  out.known_hulls.clear();
  out.hidden_pixels = 0;
  out.robot_pixels = 0;
  const size_t n = shape_.pixels();
  const bool with_robot = !in.virtual_depth.empty();
  if (in.depth.size() != n || (with_robot && (in.virtual_depth.size() != n || in.virtual_links.size() != n)))
    return Status::frame_size;
  const std::span<const float> factor = sensor_.center_rays().range_factor;

  // Known objects: the virtual image, split by link.
  if (with_robot) {
    shadow_intervals(clip_, factor, in.virtual_depth, virtual_shadow_, virtual_);
    mask_.resize(n);
    key_.resize(n);
    for (size_t p = 0; p < n; ++p) {
      mask_[p] = virtual_.cls[p] != kEmpty && in.virtual_links[p] >= 0;
      key_[p] = in.virtual_links[p];
      if (virtual_.cls[p] == kHidden) virtual_.t_near[p] = 0;  // see below
    }
    const Status s = segment_and_hull(virtual_, mask_, key_, out.known_hulls);
    if (s != Status::ok) return s;
  }

  // The real image: filters, then the shadow interval of every ray.
  std::span<const float> depth = in.depth;
  if (config_.reject_flying_pixels) {
    reject_flying_pixels(depth, shape_, config_.flying_pixels, filtered_a_);
    depth = filtered_a_;
  }
  if (config_.mean_filter) {
    depth_mean_3x3(depth, shape_, config_.mean, filtered_b_);
    depth = filtered_b_;
  }
  shadow_intervals(clip_, factor, depth, real_shadow_, real_);

  mask_.resize(n);
  for (size_t p = 0; p < n; ++p) mask_[p] = real_.cls[p] != kEmpty;
  std::span<const std::uint8_t> mask = mask_;
  if (config_.open_mask) {
    morphology_3x3(Morphology::kOpen, mask, shape_, opened_, filtered_mask_);
    mask = filtered_mask_;
  }
  key_.resize(n);
  for (size_t p = 0; p < n; ++p) {
    std::int32_t key = real_.cls[p] == kHidden ? kHiddenKey : kUnknownKey;
    // The pixel's shadow lies inside link L's virtual shadow when the virtual image shows L and
    // the real occupied interval starts no nearer than the virtual one.
    if (with_robot && mask[p] && virtual_.cls[p] != kEmpty && in.virtual_links[p] >= 0 &&
        (real_.cls[p] == kHidden ? 0.0f : real_.t_near[p]) >= virtual_.t_near[p]) {
      key = in.virtual_links[p];
      ++out.robot_pixels;
    }
    key_[p] = key;
    if (mask[p] && real_.cls[p] == kHidden) ++out.hidden_pixels;
  }
  // A hidden ray is occupied from where it enters the box; its footprint pyramid may enter the
  // box nearer than the centre ray does, so its hull starts at the optical centre (the fusion clips
  // every result to the surveilled space).
  for (size_t p = 0; p < n; ++p)
    if (real_.cls[p] == kHidden) real_.t_near[p] = 0;
  return segment_and_hull(real_, mask, key_, out.hulls);
}

SensorStage::Status SensorStage::segment_and_hull(const ShadowIntervals& iv, std::span<const std::uint8_t> mask,
                                                  std::span<const std::int32_t> key, ReusableList<ShadowHull>& hulls) {
  const LabelInputs inputs{shape_, mask, iv.t_near, iv.cls, key};
  labeller_.label(inputs, labels_);
  const auto segments = labeller_.segments();
  for (size_t s = 0; s < segments.size(); ++s) {
    const Segment& seg = segments[s];
    ShadowHull& h = hulls.push();
    h.sensor = index_;
    h.segment = static_cast<int>(hulls.size()) - 1;
    h.link = seg.key >= 0 ? seg.key : -1;
    h.pixels = seg.pixels;
    const HullStatus hs = builder_.build(labels_.data(), iv.t_near.data(), static_cast<std::int32_t>(s + 1),
                                         PixelBox{seg.x_min, seg.y_min, seg.x_max, seg.y_max}, h.polytope);
    if (hs != HullStatus::ok && hs != HullStatus::thickened) return Status::hull_failed;
  }
  return Status::ok;
}

}  // namespace cellwatch
