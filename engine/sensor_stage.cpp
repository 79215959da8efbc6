#include "engine/sensor_stage.h"

#include <algorithm>
#include <atomic>
#include <limits>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "kernels/enclosed_components.h"
#include "kernels/flying_pixel_resolution.h"
#include "kernels/footprint_dilation.h"

namespace cellwatch {

namespace {
// Segment keys besides link ids: measured unknown surface, and rays occupied from the centre.
constexpr std::int32_t kUnknownKey = -1;
constexpr std::int32_t kHiddenKey = -2;
constexpr auto kEmpty = static_cast<std::uint8_t>(PixelClass::kEmpty);
constexpr auto kHidden = static_cast<std::uint8_t>(PixelClass::kHidden);
constexpr float kInf = std::numeric_limits<float>::infinity();
// A hull costs about its segment's pixels plus this many (the far points, the hull of a few points).
constexpr long kHullPixelsPerSegment = 32;
}  // namespace

SensorStage::SensorStage(const Sensor& sensor, int sensor_index, const Aabb& clip_box, const Config& config)
    : sensor_(sensor),
      index_(sensor_index),
      config_(config),
      shape_{sensor.width(), sensor.height()},
      camera_shape_{sensor.width() * std::max(config.pool, 1), sensor.height() * std::max(config.pool, 1)},
      // Speck removal would remove an isolated invalid pixel at the camera's resolution: it
      // does not make its block invalid either.
      pooler_({.block = std::max(config.pool, 1),
               .min_range = static_cast<float>(sensor.min_range()),
               .max_range = static_cast<float>(sensor.max_range()),
               .drop_isolated_invalid = config.speck_pixels >= 2}),
      builders_{ShadowHullBuilder(sensor, clip_box, config.hull)},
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
  // Virtual images: pulled by the known margin (less 2 x the known hull slack, see Config),
  // nothing hidden where the robot is absent, and any depth is valid (a robot nearer than
  // min_range still blocks the view).
  const double slack = std::clamp(config.known_hull_slack, 0.0,
                                  0.125 * std::max(0.0, static_cast<double>(config.known_margin) - config.noise_margin));
  virtual_shadow_ = ShadowConfig{.noise_margin = static_cast<float>(config.known_margin - 2 * slack),
                                 .noise_margin_per_m = config.known_margin_per_m,
                                 .min_range = 0,
                                 .max_range = std::numeric_limits<float>::infinity(),
                                 .invalid_is_empty = true,
                                 .near_keep = near_keep()};
  // The virtual pass's margin is 2 x slack less, so each virtual near depth lies at least
  // near_keep * 2 slack / range_factor farther (a depth value): pulling the hulls' near points by
  // the least such shift (less 0.1 % for the float rounding of the depths) keeps them within the
  // exact hulls.
  const std::vector<float>& factors = rays.range_factor;
  const float widest = factors.empty() ? 1.0f : *std::max_element(factors.begin(), factors.end());
  known_pull_ = 0.999 * near_keep() * 2 * slack / widest;
}

float SensorStage::near_keep() const {
  // The footprint slope pulls every near depth towards the sensor by that many footprint widths.
  return static_cast<float>(std::max(0.0, 1.0 - config_.footprint_slope / focal_));
}

SensorStage::Status SensorStage::run(const Input& in, Output& out) {
  out.hulls.clear();
  out.known_hulls.clear();
  out.hidden_pixels = out.robot_pixels = out.speck_pixels = 0;
  const size_t n = camera_shape_.pixels();
  const bool with_robot = !in.virtual_depth.empty();
  if (in.depth.size() != n || (with_robot && (in.virtual_depth.size() != n || in.virtual_links.size() != n)))
    return Status::frame_size;
  if (with_robot) {
    const Status s = virtual_pass(config_.pool > 1 ? pool_virtual(in) : in, out);
    if (s != Status::ok) return s;
  }
  const std::span<const float> filtered = filter_real(in.depth);
  const std::span<const float> depth = config_.pool > 1 ? pool_real(filtered) : filtered;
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
  return segment_and_hull(real_near_, fringe_joined(), key_, with_robot ? &out.known_hulls : nullptr, out.hulls, 0);
}

std::span<const float> SensorStage::pool_real(std::span<const float> filtered) {
  pooler_.pool(filtered, camera_shape_, pooled_);  // sizes checked in run: cannot fail
  // A kept flying pixel's fringe joins its surface at the block it lies in (fringe_joined only
  // adds connections, so any set of pixels it is given keeps the hulls conservative).
  const auto w = static_cast<std::uint32_t>(camera_shape_.width), k = static_cast<std::uint32_t>(config_.pool);
  const auto pw = static_cast<std::uint32_t>(shape_.width);
  for (std::uint32_t& m : kept_flying_) m = (m / w / k) * pw + (m % w) / k;
  std::sort(kept_flying_.begin(), kept_flying_.end());
  kept_flying_.erase(std::unique(kept_flying_.begin(), kept_flying_.end()), kept_flying_.end());
  return pooled_;
}

SensorStage::Input SensorStage::pool_virtual(const Input& in) {
  pool_nearest_body(in.virtual_depth, in.virtual_links, camera_shape_, config_.pool, pooled_virtual_, pooled_links_);
  return {in.depth, pooled_virtual_, pooled_links_};
}

SensorStage::Status SensorStage::virtual_pass(const Input& in, Output& out) {
  // Known objects: the virtual image, one segment (or more) per link.
  place_known_window(known_near_depths(in));
  const Status s = segment_and_hull(virtual_near_, {}, virtual_links_, nullptr, out.known_hulls, known_pull_);
  virtual_labels_.assign(labels_.begin(), labels_.end());
  return s;
}

ImageWindow SensorStage::known_near_depths(const Input& in) {
  // A pixel whose link is none is none after masking, and each later step reaches one pixel
  // (the mean, each dilation): outside the known pixels' bounding box grown by that reach, every
  // result is none (near +inf, link -1). Inside, the window holds every pixel a result reads, and
  // the kernels' "no neighbour beyond the image" at the window's edge equals the none there.
  const int passes = (config_.dilate_footprints ? 1 : 0) + config_.extra_known_dilations;
  const ImageWindow win =
      bounding_window(shape_, std::max(passes, 1), [&](size_t p) { return in.virtual_links[p] >= 0; });
  if (win.empty()) return win;
  const ImageShape ws = win.shape();
  const int w = shape_.width;
  // The same depth filter as the real image gets, so that the two stay comparable pixel by pixel
  // (a mean blends neighbouring links alike in both). Pooled, the real mean ran on the camera's
  // pixels, and a block reads the nearest (see Config::pool).
  copy_from_window<float>(in.virtual_depth, w, win, win_depth_);
  std::span<const float> vdepth = win_depth_;
  if (config_.mean_filter && config_.pool == 1) {
    depth_mean_3x3(vdepth, ws, config_.mean, filtered_b_);
    vdepth = filtered_b_;
  }
  // The static clip and range factors are read in place at the window.
  shadow_intervals(clip_, sensor_.center_rays().range_factor, w, win, vdepth, virtual_shadow_, virtual_);
  win_near0_.swap(virtual_.near_depth);
  copy_from_window<std::int32_t>(in.virtual_links, w, win, win_links_in_);
  win_links0_.resize(win_links_in_.size());
  for (size_t p = 0; p < win_links0_.size(); ++p) {  // one pass, branch-free
    const bool none = win_links_in_[p] < 0 || win_near0_[p] == kInf;
    win_near0_[p] = none ? kInf : win_near0_[p];
    win_links0_[p] = none ? -1 : win_links_in_[p];
  }
  // The first dilation reads the undilated images (kept for the real pass): no copy before it.
  if (passes == 0) {
    win_near_ = win_near0_;
    win_links_ = win_links0_;
  }
  for (int k = 0; k < passes; ++k) {
    dilate_footprints(k == 0 ? win_near0_ : win_near_, k == 0 ? win_links0_ : win_links_, ws, dilation_depth_,
                      dilation_links_);
    win_near_.swap(dilation_depth_);
    win_links_.swap(dilation_links_);
  }
  return win;
}

void SensorStage::place_known_window(const ImageWindow& win) {
  // The full images hold data only in the last window: clear that, then copy this one in.
  const size_t n = shape_.pixels();
  const int w = shape_.width;
  if (virtual_near_.size() != n) {
    for (auto* d : {&virtual_near0_, &virtual_near_}) d->assign(n, kInf);
    for (auto* l : {&virtual_links0_, &virtual_links_}) l->assign(n, -1);
  } else {
    for (auto* d : {&virtual_near0_, &virtual_near_}) fill_window(placed_, w, kInf, std::span<float>(*d));
    for (auto* l : {&virtual_links0_, &virtual_links_}) fill_window(placed_, w, std::int32_t{-1}, std::span<std::int32_t>(*l));
  }
  placed_ = win;
  if (win.empty()) return;
  copy_into_window<float>(win_near0_, win, w, virtual_near0_);
  copy_into_window<float>(win_near_, win, w, virtual_near_);
  copy_into_window<std::int32_t>(win_links0_, win, w, virtual_links0_);
  copy_into_window<std::int32_t>(win_links_, win, w, virtual_links_);
}

std::span<const float> SensorStage::filter_real(std::span<const float> depth) {
  // At the camera's resolution (pooling comes after).
  if (config_.reject_flying_pixels) {
    reject_flying_pixels(depth, camera_shape_, config_.flying_pixels, filtered_a_);
    resolve_flying_pixels(depth, camera_shape_, filtered_a_, kept_flying_);
    depth = filtered_a_;
  }
  if (config_.mean_filter) {
    depth_mean_3x3(depth, camera_shape_, config_.mean, filtered_b_);
    depth = filtered_b_;
  }
  return depth;
}

std::span<const float> SensorStage::fringe_joined() {
  // A rejected flying pixel m that kept its reading (most often a mix of a surface and what lies
  // behind it) spreads that reading into its window by the dilation: a fringe one pixel wide
  // beyond the surface's edge, too far from the surface to be depth-continuous with it. Alone it
  // would be a segment of its own (one more hull per sensor: more tuples and fragments in fusion).
  // In a second continuity image, the pixels of m's window whose near depth is m's reading take
  // the nearest near depth of the window, where that pixel has their key; pixels continuous in
  // either image are connected, so the fringe joins the surface's segment and stays joined to
  // whatever it touched before (connections only add: segments only merge, never split; a
  // replacing image split fringes off their neighbours, measured worse). Keys still split.
  // Hulls are built from the true near depths, and a segment's hull holds every one of its
  // pixels' shadows, so merging keeps the obstacles conservative.
  if (kept_flying_.empty()) return {};
  join_t_.assign(real_near_.begin(), real_near_.end());
  for (const std::uint32_t m : kept_flying_) {
    const float reading = near_[m];
    if (!(reading > 0 && reading < kInf)) continue;  // outside the box, or occupied from the centre
    size_t nearest = m;
    any_in_window_3x3(shape_, m, [&](size_t q) {
      if (near_[q] > 0 && near_[q] < near_[nearest]) nearest = q;
      return false;
    });
    any_in_window_3x3(shape_, m, [&](size_t p) {
      if (real_near_[p] == reading && key_[p] == key_[nearest]) join_t_[p] = std::min(join_t_[p], near_[nearest]);
      return false;
    });
  }
  return join_t_;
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
      const bool known = (d < kInf) & (label[p] > 0) & (d >= vnear[p]);  // bitwise: no branch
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
  const auto valid = [&](size_t p) { return valid_reading(depth[p], lo, hi); };
  const auto every = [](size_t) { return true; };
  const auto connected = [&](size_t p, size_t q) {
    return readings_joined(depth[p], depth[q], lo, hi, jump_abs, jump_rel);  // depth_component_starts' rule
  };
  // A speck's true extent is known to be small only when every neighbouring centre ray saw past
  // it: a valid measurement farther away (for a dropout component: any valid measurement). The
  // image border, invalid neighbours and nearer neighbours (an occluder: the thing may continue
  // behind it) leave it open. A farther neighbour bounds it even when that neighbour is a known
  // body: to continue behind the body the surface would have to fall away by more than the
  // footprint slope allows, and within that slope the body's own dilated near depth covers it.
  const auto bounds = [&](size_t p, size_t q) { return valid(q) && (!valid(p) || depth[q] > depth[p]); };
  depth_component_starts(depth, shape_, lo, hi, jump_abs, jump_rel, starts_);  // the few pixels to test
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
                            },
                            starts_);
}

void SensorStage::join_known_holes(Output& out) {
  // Before dilation: small unknown components enclosed by known pixels (and measured-empty ones) —
  // a robot pixel measured nearer than the match tolerance allows (noise), not an object: anything
  // that small is below the detection capability. They start where the known part starts (or, off
  // its virtual silhouette, are left to the footprint dilation of their known neighbours). A hole
  // at the image border, or next to anything else occupied, may be part of something larger.
  const size_t n = near_.size();
  // Bitwise, not short-circuit: the mask's pass has no branch (the compiler vectorises it).
  auto known_at = [&](size_t p) {
    const bool body = virtual_links0_[p] >= 0, occupied = near_[p] < kInf, behind = near_[p] >= virtual_near0_[p];
    return body & occupied & behind;
  };
  mask_.resize(n);
  for (size_t p = 0; p < n; ++p) {
    const bool known = known_at(p);
    mask_[p] = (near_[p] < kInf) & !known;
  }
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

size_t SensorStage::split_into_runs(std::span<const Segment> segments) {
  if (builders_.size() == 1) {  // the first call: two builders per thread of the arena
    const int threads = tbb::this_task_arena::max_concurrency();
    while (threads > 1 && static_cast<int>(builders_.size()) < 2 * threads) builders_.push_back(builders_.front());
  }
  const size_t runs = std::min(builders_.size(), segments.size());
  long total = 0;
  for (const Segment& seg : segments) total += seg.pixels + kHullPixelsPerSegment;
  run_end_.assign(runs, segments.size());
  long sum = 0;
  for (size_t s = 0, r = 0; s < segments.size() && r + 1 < runs; ++s) {
    sum += segments[s].pixels + kHullPixelsPerSegment;
    while (r + 1 < runs && sum * static_cast<long>(runs) >= total * static_cast<long>(r + 1)) run_end_[r++] = s + 1;
  }
  return runs;
}

SensorStage::Status SensorStage::segment_and_hull(std::span<const float> near, std::span<const float> t_also,
                                                  std::span<const std::int32_t> key,
                                                  const ReusableList<ShadowHull>* key_hulls,
                                                  ReusableList<ShadowHull>& hulls, double pull) {
  classify_near_depths(near, classes_);
  // A class is nonzero in a segment. The real pass (key_hulls given) joins each known key's pixels.
  const LabelInputs inputs{shape_, classes_, near, classes_, key, t_also, key_hulls && config_.join_known_segments};
  labeller_.label(inputs, labels_);
  const auto segments = labeller_.segments();
  const size_t first = hulls.size();
  for (const Segment& seg : segments) {
    ShadowHull& h = hulls.push();
    h.sensor = index_;
    h.segment = static_cast<int>(hulls.size()) - 1;
    h.link = seg.key < 0 ? -1 : (key_hulls ? (*key_hulls)[static_cast<size_t>(seg.key) - 1].link : seg.key);
    h.pixels = seg.pixels;
    h.x_min = seg.x_min, h.y_min = seg.y_min, h.x_max = seg.x_max, h.y_max = seg.y_max;
  }
  // The hulls are independent and built in parallel: a thread done with its own sensor builds
  // hulls of a busier one (otherwise the per-sensor section lasts as long as its slowest sensor,
  // and a cell with fewer sensors than threads leaves cores idle). Each run of segments has a
  // builder of its own: which builder builds a segment does not depend on the threads' timing, so
  // neither do the builders' scratch sizes (no allocation once warmed up) nor, like every hull,
  // their results.
  const size_t runs = split_into_runs(segments);
  std::atomic<bool> failed{false};
  tbb::parallel_for(
      size_t{0}, runs,
      [&](size_t r) {
        for (size_t s = r == 0 ? 0 : run_end_[r - 1]; s < run_end_[r]; ++s) {
          const Segment& seg = segments[s];
          const HullStatus hs = builders_[r].build(labeller_.runs(static_cast<std::int32_t>(s + 1)), near.data(),
                                                   PixelBox{seg.x_min, seg.y_min, seg.x_max, seg.y_max},
                                                   hulls[first + s].polytope, pull);
          if (hs != HullStatus::ok && hs != HullStatus::thickened) failed.store(true, std::memory_order_relaxed);
        }
      },
      tbb::simple_partitioner{});
  return failed.load() ? Status::hull_failed : Status::ok;
}

}  // namespace cellwatch
