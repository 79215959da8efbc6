#include "engine/sensor_stage.h"

#include <algorithm>
#include <limits>

#include "kernels/enclosed_components.h"
#include "kernels/footprint_dilation.h"

namespace cellwatch {

namespace {
// Segment keys besides link ids: measured unknown surface, and rays occupied from the centre.
constexpr std::int32_t kUnknownKey = -1;
constexpr std::int32_t kHiddenKey = -2;
constexpr auto kEmpty = static_cast<std::uint8_t>(PixelClass::kEmpty);
constexpr auto kHidden = static_cast<std::uint8_t>(PixelClass::kHidden);
constexpr float kInf = std::numeric_limits<float>::infinity();
}  // namespace

SensorStage::SensorStage(const Sensor& sensor, int sensor_index, const Aabb& clip_box, const Config& config)
    : sensor_(sensor),
      index_(sensor_index),
      config_(config),
      shape_{sensor.width(), sensor.height()},
      builder_(sensor, clip_box, config.hull),
      labeller_(config.segmentation),
      focal_(std::min(sensor.intrinsics().fx, sensor.intrinsics().fy)) {
  const RayGrid& rays = sensor.center_rays();
  const PixelRays pixel_rays{rays.x_W, rays.y_W, rays.z_W, rays.range_factor};
  clip_rays_to_box(pixel_rays, sensor.origin_W(), clip_box, clip_);
  real_shadow_ = ShadowConfig{.noise_margin = config.noise_margin,
                              .noise_margin_per_m = config.noise_margin_per_m,
                              .min_range = static_cast<float>(sensor.min_range()),
                              .max_range = static_cast<float>(sensor.max_range()),
                              .invalid_is_empty = config.invalid_is_empty,
                              .near_keep = near_keep()};
  // Virtual images: pulled by the known margin, nothing hidden where the robot is absent, and any
  // depth is valid (a robot nearer than min_range still blocks the view).
  virtual_shadow_ = ShadowConfig{.noise_margin = config.known_margin,
                                 .noise_margin_per_m = config.known_margin_per_m,
                                 .min_range = 0,
                                 .max_range = std::numeric_limits<float>::infinity(),
                                 .invalid_is_empty = true,
                                 .near_keep = near_keep()};
}

float SensorStage::near_keep() const {
  // The footprint slope pulls every near depth towards the sensor by that many footprint widths.
  return static_cast<float>(std::max(0.0, 1.0 - config_.footprint_slope / focal_));
}

void SensorStage::resolve_flying_pixels(std::span<const float> depth, std::vector<float>& rejected) const {
  // A mixed pixel's footprint holds the foreground and the background. Footprint dilation already
  // starts it at the foreground neighbour's depth, so the pixel itself takes the background's
  // (its farthest valid neighbour): its in-between depth never spreads to the neighbours. Marking
  // it invalid instead would occupy its whole ray.
  const int w = shape_.width, h = shape_.height;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const size_t p = static_cast<size_t>(v) * w + u;
      if (!(is_positive_finite(depth[p]) && !is_positive_finite(rejected[p]))) continue;
      float far = depth[p];
      for (int y = std::max(0, v - 1); y <= std::min(h - 1, v + 1); ++y)
        for (int x = std::max(0, u - 1); x <= std::min(w - 1, u + 1); ++x) {
          const float d = depth[static_cast<size_t>(y) * w + x];
          if (is_positive_finite(d) && d > far) far = d;
        }
      rejected[p] = far;
    }
}

SensorStage::Status SensorStage::run(const Input& in, Output& out) {
  out.hulls.clear();
  out.known_hulls.clear();
  out.hidden_pixels = out.robot_pixels = out.speck_pixels = 0;
  const size_t n = shape_.pixels();
  const bool with_robot = !in.virtual_depth.empty();
  if (in.depth.size() != n || (with_robot && (in.virtual_depth.size() != n || in.virtual_links.size() != n)))
    return Status::frame_size;
  if (with_robot) {
    const Status s = virtual_pass(in, out);
    if (s != Status::ok) return s;
  }
  const std::span<const float> depth = filter_real(in.depth);
  shadow_intervals(clip_, sensor_.center_rays().range_factor, depth, real_shadow_, real_);
  near_.swap(real_.near_depth);  // the stage edits its copy (specks); no copy pass
  if (config_.speck_pixels > 0) {
    remove_specks(depth, with_robot, out);
    if (with_robot) join_known_holes(out);
  }
  if (config_.dilate_footprints) {
    dilate_footprints(near_, shape_, real_near_);
  } else {
    real_near_ = near_;
  }
  key_real_pixels(with_robot, out);
  return segment_and_hull(real_near_, key_, with_robot ? &out.known_hulls : nullptr, out.hulls);
}

SensorStage::Status SensorStage::virtual_pass(const Input& in, Output& out) {
  // Known objects: the virtual image, one segment (or more) per link. It goes through the same
  // depth filter as the real one, so that the two stay comparable pixel by pixel (a mean blends
  // neighbouring links alike in both).
  std::span<const float> vdepth = in.virtual_depth;
  if (config_.mean_filter) {
    depth_mean_3x3(vdepth, shape_, config_.mean, filtered_b_);
    vdepth = filtered_b_;
  }
  shadow_intervals(clip_, sensor_.center_rays().range_factor, vdepth, virtual_shadow_, virtual_);
  virtual_near0_.swap(virtual_.near_depth);
  virtual_links0_.resize(in.virtual_links.size());
  for (size_t p = 0; p < virtual_links0_.size(); ++p) {  // one pass, branch-free
    const bool none = in.virtual_links[p] < 0 || virtual_near0_[p] == kInf;
    virtual_near0_[p] = none ? kInf : virtual_near0_[p];
    virtual_links0_[p] = none ? -1 : in.virtual_links[p];
  }
  // The first dilation reads the undilated images (kept for the real pass): no copy before it.
  const int passes = (config_.dilate_footprints ? 1 : 0) + config_.extra_known_dilations;
  if (passes == 0) {
    virtual_near_ = virtual_near0_;
    virtual_links_ = virtual_links0_;
  }
  for (int k = 0; k < passes; ++k) {
    dilate_footprints(k == 0 ? virtual_near0_ : virtual_near_, k == 0 ? virtual_links0_ : virtual_links_, shape_,
                      dilation_depth_, dilation_links_);
    virtual_near_.swap(dilation_depth_);
    virtual_links_.swap(dilation_links_);
  }
  const Status s = segment_and_hull(virtual_near_, virtual_links_, nullptr, out.known_hulls);
  virtual_labels_.assign(labels_.begin(), labels_.end());
  return s;
}

std::span<const float> SensorStage::filter_real(std::span<const float> depth) {
  if (config_.reject_flying_pixels) {
    reject_flying_pixels(depth, shape_, config_.flying_pixels, filtered_a_);
    resolve_flying_pixels(depth, filtered_a_);
    depth = filtered_a_;
  }
  if (config_.mean_filter) {
    depth_mean_3x3(depth, shape_, config_.mean, filtered_b_);
    depth = filtered_b_;
  }
  return depth;
}

void SensorStage::key_real_pixels(bool with_robot, Output& out) {
  // The pixel's shadow lies inside the shadow of the virtual segment there when the real occupied
  // interval starts no nearer than the virtual one. Keyed by that virtual segment (not just its
  // link), every real known segment lies within one virtual segment, so its hull lies within
  // that segment's hull.
  // Branch-free, one loop per case, so that the compiler vectorises it (32-bit lanes throughout).
  key_.resize(real_near_.size());
  const size_t n = key_.size();
  const float* near = real_near_.data();
  std::int32_t* key = key_.data();
  int robot = 0, hidden = 0;
  if (with_robot) {
    const std::int32_t* label = virtual_labels_.data();
    const float* vnear = virtual_near_.data();
    for (size_t p = 0; p < n; ++p) {
      const float d = near[p];
      const bool known = d < kInf && label[p] > 0 && d >= vnear[p];
      const std::int32_t k = known ? label[p] : (d == 0 ? kHiddenKey : kUnknownKey);
      key[p] = k;
      robot += known;
      hidden += d == 0;
    }
  } else {
    for (size_t p = 0; p < n; ++p) {
      const float d = near[p];
      key[p] = d == 0 ? kHiddenKey : kUnknownKey;
      hidden += d == 0;
    }
  }
  out.robot_pixels += robot;
  out.hidden_pixels += hidden;
}

void SensorStage::remove_specks(std::span<const float> depth, bool with_robot, Output& out) {
  // Components of the whole image: valid pixels by depth continuity, invalid ones among themselves.
  const float lo = static_cast<float>(sensor_.min_range()), hi = static_cast<float>(sensor_.max_range());
  const float jump_abs = config_.segmentation.jump_abs, jump_rel = config_.segmentation.jump_rel;
  const auto valid = [&](size_t p) {
    const float d = depth[p];
    return d > 0 && d >= lo && d <= hi && d < kInf;
  };
  const auto every = [](size_t) { return true; };
  const auto connected = [&](size_t p, size_t q) {
    const bool vp = valid(p);
    return vp == valid(q) && (!vp || depth_continuous(depth[p], depth[q], jump_abs, jump_rel));
  };
  // A speck's true extent is known to be small only when every neighbouring centre ray saw past
  // it: a valid measurement farther away (for a dropout component: any valid measurement). The
  // image border, invalid neighbours and nearer neighbours (an occluder: the thing may continue
  // behind it) leave it open. A farther neighbour bounds it even when that neighbour is a known
  // body: to continue behind the body the surface would have to fall away by more than the
  // footprint slope allows, and within that slope the body's own dilated near depth covers it.
  const auto bounds = [&](size_t p, size_t q) { return valid(q) && (!valid(p) || depth[q] > depth[p]); };
  small_enclosed_components(shape_, config_.speck_pixels, every, connected, bounds, component_,
                            [&](std::span<const size_t> speck) {
                              for (const size_t p : speck) {
                                if (near_[p] == kInf) continue;
                                ++out.speck_pixels;
                                // Inside a known body's silhouette the pixel reverts to the body (a
                                // robot pixel measured too near); elsewhere it is removed.
                                near_[p] = with_robot && virtual_links0_[p] >= 0
                                               ? std::max(near_[p], virtual_near0_[p])
                                               : kInf;
                              }
                            });
}

void SensorStage::join_known_holes(Output& out) {
  // Before dilation: small unknown components enclosed by known pixels (and measured-empty ones) —
  // a robot pixel measured nearer than the match tolerance allows (noise), not an object: anything
  // that small is below the detection capability. They start where the known part starts (or, off
  // its virtual silhouette, are left to the footprint dilation of their known neighbours). A hole
  // at the image border, or next to anything else occupied, may be part of something larger.
  const size_t n = near_.size();
  auto known_at = [&](size_t p) { return virtual_links0_[p] >= 0 && near_[p] < kInf && near_[p] >= virtual_near0_[p]; };
  mask_.resize(n);
  for (size_t p = 0; p < n; ++p) mask_[p] = near_[p] < kInf && !known_at(p);
  // Bounded by pixels empty by measurement (the ray saw through the box; not emptied by speck
  // removal) and by known pixels (at least one) whose occupied interval starts farther than the
  // hole's: a known body nearer than the hole may hide the rest of what the hole shows (an object
  // peeking out from behind the robot). A dropout (occupied from the centre) is bounded by any
  // known neighbour. A hole's pixels are never 4-adjacent to another hole's, so editing one leaves
  // the judgement of the others as it was.
  const auto in = [&](size_t p) { return mask_[p] != 0; };
  const auto connected = [](size_t, size_t) { return true; };
  const auto bounds = [&](size_t p, size_t q) {
    if (!known_at(q)) return real_.cls[q] == kEmpty;
    return real_.cls[p] == kHidden || near_[q] > near_[p];
  };
  const size_t w = static_cast<size_t>(shape_.width);
  small_enclosed_components(shape_, config_.speck_pixels, in, connected, bounds, component_,
                            [&](std::span<const size_t> hole) {
                              bool touches_known = false;
                              for (const size_t p : hole)
                                for (const size_t q : {p - 1, p + 1, p - w, p + w}) touches_known |= known_at(q);
                              if (!touches_known) return;
                              for (const size_t p : hole) {
                                near_[p] = virtual_links0_[p] >= 0 ? std::max(near_[p], virtual_near0_[p]) : kInf;
                                ++out.speck_pixels;
                              }
                            });
}

SensorStage::Status SensorStage::segment_and_hull(std::span<const float> near, std::span<const std::int32_t> key,
                                                  const ReusableList<ShadowHull>* key_hulls,
                                                  ReusableList<ShadowHull>& hulls) {
  classify_near_depths(near, classes_);
  const LabelInputs inputs{shape_, classes_, near, classes_, key};  // a class is nonzero in a segment
  labeller_.label(inputs, labels_);
  const auto segments = labeller_.segments();
  for (size_t s = 0; s < segments.size(); ++s) {
    const Segment& seg = segments[s];
    ShadowHull& h = hulls.push();
    h.sensor = index_;
    h.segment = static_cast<int>(hulls.size()) - 1;
    h.link = seg.key < 0 ? -1 : (key_hulls ? (*key_hulls)[static_cast<size_t>(seg.key) - 1].link : seg.key);
    h.pixels = seg.pixels;
    const HullStatus hs = builder_.build(labeller_.runs(static_cast<std::int32_t>(s + 1)), near.data(),
                                         PixelBox{seg.x_min, seg.y_min, seg.x_max, seg.y_max}, h.polytope);
    if (hs != HullStatus::ok && hs != HullStatus::thickened) return Status::hull_failed;
  }
  return Status::ok;
}

}  // namespace cellwatch
