#include "kernels/shadow_interval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/image_kernels_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::same_bits;
using testing::same_values;

using testing::kInf;
using testing::kNaN;
constexpr auto kEmpty = static_cast<std::uint8_t>(PixelClass::kEmpty);
constexpr auto kSurface = static_cast<std::uint8_t>(PixelClass::kSurface);
constexpr auto kHidden = static_cast<std::uint8_t>(PixelClass::kHidden);

class ShadowInterval : public testing::SimdTargetTest {};
CELLWATCH_INSTANTIATE_FOR_SIMD_TARGETS(ShadowInterval);

struct Rays {
  std::vector<float> dx, dy, dz, factor;
  PixelRays view() const { return {dx, dy, dz, factor}; }
  void add(Vec3 d, float f = 1) {
    d = normalized(d);
    dx.push_back(static_cast<float>(d.x));
    dy.push_back(static_cast<float>(d.y));
    dz.push_back(static_cast<float>(d.z));
    factor.push_back(f);
  }
};

// All three entry points on all targets must agree bit for bit with the reference; returns it.
ShadowIntervals run_all(const Rays& rays, const Vec3& origin, const Aabb& box,
                        const std::vector<float>& depth, const ShadowConfig& config) {
  ShadowIntervals ref, fused, split;
  RayBoxClip clip, clip_ref;
  EXPECT_TRUE(reference::shadow_intervals(rays.view(), origin, box, depth, config, ref));
  EXPECT_TRUE(shadow_intervals(rays.view(), origin, box, depth, config, fused));
  EXPECT_TRUE(clip_rays_to_box(rays.view(), origin, box, clip));
  EXPECT_TRUE(reference::clip_rays_to_box(rays.view(), origin, box, clip_ref));
  EXPECT_TRUE(shadow_intervals(clip, rays.factor, depth, config, split));
  const int w = static_cast<int>(depth.size());
  EXPECT_TRUE(same_bits(clip_ref.t_in, clip.t_in, w)) << "clip t_in";
  EXPECT_TRUE(same_bits(clip_ref.t_out, clip.t_out, w)) << "clip t_out";
  for (const ShadowIntervals* s : {&fused, &split}) {
    EXPECT_TRUE(same_bits(ref.t_near, s->t_near, w)) << (s == &fused ? "fused" : "split");
    EXPECT_TRUE(same_bits(ref.t_far, s->t_far, w)) << (s == &fused ? "fused" : "split");
    EXPECT_TRUE(same_bits(ref.near_depth, s->near_depth, w)) << (s == &fused ? "fused" : "split");
    EXPECT_TRUE(same_values<std::uint8_t>(ref.cls, s->cls, w)) << (s == &fused ? "fused" : "split");
  }
  return ref;
}

TEST_P(ShadowInterval, ClassifiesAlongOneRay) {
  // Sensor at the origin looking along +x into the box x in [2, 4]: t_in = 2, t_out = 4. Values
  // are binary-exact so that the ties are exact too.
  const Aabb box = Aabb::from_min_max({2, -1, -1}, {4, 1, 1});
  const std::vector<float> depth = {1.0f,  2.25f, 3.0f, 4.25f, 5.0f, kNaN,
                                    0.0f, -1.0f, kInf, 9.0f,  0.125f};
  Rays rays;
  for (std::size_t i = 0; i < depth.size(); ++i) rays.add({1, 0, 0});
  ShadowConfig config;
  config.noise_margin = 0.25f;
  config.min_range = 0.25f;
  config.max_range = 8.0f;
  const auto out = run_all(rays, {0, 0, 0}, box, depth, config);
  const std::uint8_t cls[] = {kHidden, kHidden, kSurface, kEmpty,  kEmpty, kHidden,
                              kHidden, kHidden, kHidden,  kHidden, kHidden};
  for (std::size_t i = 0; i < depth.size(); ++i) {
    EXPECT_EQ(out.cls[i], cls[i]) << i;
    if (cls[i] == kHidden) {  // surface in front of the box, at its entry, or unknown
      EXPECT_EQ(out.t_near[i], 2.0f) << i;
      EXPECT_EQ(out.t_far[i], 4.0f) << i;
    }
    if (cls[i] == kEmpty) {  // seen through the box (s = 4 = t_out is a tie: empty)
      EXPECT_EQ(out.t_near[i], kInf) << i;
      EXPECT_EQ(out.t_far[i], -kInf) << i;
    }
  }
  EXPECT_EQ(out.t_near[2], 2.75f);
  EXPECT_EQ(out.t_far[2], 4.0f);

  // The unsafe option turns exactly the invalid pixels empty.
  config.invalid_is_empty = true;
  const auto unsafe = run_all(rays, {0, 0, 0}, box, depth, config);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    EXPECT_EQ(unsafe.cls[i], i >= 5 ? kEmpty : cls[i]) << i;
  }
}

TEST_P(ShadowInterval, AxisParallelRaysAndBoxFaces) {
  const Aabb box = Aabb::from_min_max({0, 0, 0}, {1, 2, 3});
  const std::vector<float> far(8, 100.0f);
  Rays rays;
  rays.add({0, 1, 0});    // origin on the face x = 0, parallel to it: inside the closed slab
  rays.add({-0.0, 1, -0.0});
  rays.add({0, -1, 0});   // away from the box
  rays.add({1, 0, 0});    // along the face y = 0 ... but z = -1 is outside the z slab
  rays.add({0, 0, 1});    // up through the box at x = 0 (face), y = 0.5
  rays.add({1, 1, 1});    // diagonal, enters through the face x = 0 at t = 0
  rays.add({-1, 0, 0});
  rays.add({0, 0, -1});
  const Vec3 origin{0, -1, 0.5};
  const auto out = run_all(rays, origin, box, std::vector<float>(8, kNaN), {});
  EXPECT_EQ(out.cls[0], kHidden);
  EXPECT_EQ(out.t_near[0], 1.0f);
  EXPECT_EQ(out.t_far[0], 3.0f);
  EXPECT_EQ(out.cls[1], kHidden);
  EXPECT_EQ(out.t_near[1], 1.0f);
  EXPECT_EQ(out.cls[2], kEmpty);
  EXPECT_EQ(out.cls[3], kEmpty);  // y = -1 stays outside the y slab
  EXPECT_EQ(out.cls[4], kEmpty);  // y = -1 outside as well
  EXPECT_EQ(out.cls[6], kEmpty);
  // Origin inside the box: t_in = 0.
  const auto inside = run_all(rays, {0.5, 1, 1.5}, box, far, {});
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(inside.cls[i], kEmpty) << i;  // measured at 100 m: seen through
  }
  const auto inside_unknown = run_all(rays, {0.5, 1, 1.5}, box, std::vector<float>(8, 0.0f), {});
  EXPECT_EQ(inside_unknown.t_near[0], 0.0f);
  EXPECT_EQ(inside_unknown.t_far[0], 1.0f);
  EXPECT_EQ(inside_unknown.t_far[7], 1.5f);
  // An empty box is missed by every ray.
  const auto none = run_all(rays, {0.5, 1, 1.5}, Aabb{}, std::vector<float>(8, 0.0f), {});
  for (int i = 0; i < 8; ++i) EXPECT_EQ(none.cls[i], kEmpty) << i;
}

TEST_P(ShadowInterval, RangeFactorTurnsPlanarDepthIntoRange) {
  // A planar sensor looking along +x: a pixel at 60 degrees off axis measures z-depth 3 (here x),
  // its range is 3 / cos(60) = 6; the box spans x in [2, 4] (range 4 .. 8 along this ray).
  const Aabb box = Aabb::from_min_max({2, -10, -1}, {4, 10, 1});
  Rays rays;
  rays.add({0.5, std::sqrt(3.0) / 2, 0}, 2.0f);
  const auto out = run_all(rays, {0, 0, 0}, box, {3.0f}, {});
  EXPECT_EQ(out.cls[0], kSurface);
  EXPECT_NEAR(out.t_near[0], 6.0f, 1e-5);
  EXPECT_NEAR(out.t_far[0], 8.0f, 1e-5);
}

// Double-precision slab test, written independently of the kernels (parallel as the header
// defines it: 1/dir overflows float).
struct OracleClip {
  double t_in, t_out;
};
OracleClip oracle_clip(const Vec3& o, const Vec3& dir, const Aabb& box) {
  double t_in = 0;
  double t_out = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::isinf(1.0f / static_cast<float>(dir[a]))) {
      if (o[a] < box.min[a] || o[a] > box.max[a]) return {1, 0};
      continue;
    }
    double t1 = (box.min[a] - o[a]) / dir[a];
    double t2 = (box.max[a] - o[a]) / dir[a];
    if (t1 > t2) std::swap(t1, t2);
    t_in = std::max(t_in, t1);
    t_out = std::min(t_out, t2);
  }
  return {t_in, t_out};
}

float random_component(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double p = u(rng);
  if (p < 0.08) return 0.0f;
  if (p < 0.12) return -0.0f;
  if (p < 0.14) return (u(rng) < 0.5 ? 1 : -1) * std::numeric_limits<float>::denorm_min() * 7;
  return static_cast<float>(2 * u(rng) - 1);
}

TEST_P(ShadowInterval, MatchesDoubleOracleAndReferenceOnRandomScenes) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  const int scenes = testing::property_cases(300);
  std::size_t counts[3] = {0, 0, 0};
  Rays rays;
  std::vector<float> depth;
  for (int scene = 0; scene < scenes; ++scene) {
    const Vec3 lo{u(rng) * 4 - 2, u(rng) * 4 - 2, u(rng) * 2 - 1};
    const Aabb box = Aabb::from_min_max(lo, lo + Vec3{0.1 + 3 * u(rng), 0.1 + 3 * u(rng), 0.1 + 2 * u(rng)});
    Vec3 origin{u(rng) * 8 - 4, u(rng) * 8 - 4, u(rng) * 4 - 2};
    // Sometimes on a face, edge or corner of the box (binary-exact coordinates).
    for (int a = 0; a < 3; ++a) {
      if (u(rng) < 0.15) origin[a] = u(rng) < 0.5 ? box.min[a] : box.max[a];
    }
    ShadowConfig config;
    config.noise_margin = static_cast<float>(u(rng) * 0.1);
    config.noise_margin_per_m = static_cast<float>(u(rng) < 0.5 ? 0.0 : u(rng) * 0.05);
    config.min_range = static_cast<float>(u(rng) * 0.5);
    config.max_range = u(rng) < 0.2 ? kInf : static_cast<float>(4 + u(rng) * 6);
    config.invalid_is_empty = u(rng) < 0.2;
    config.near_keep = u(rng) < 0.3 ? 1.0f : static_cast<float>(0.9 + 0.1 * u(rng));
    const std::size_t n = 1 + static_cast<std::size_t>(u(rng) * 300);
    rays = {};
    depth.clear();
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 dir;
      do {
        dir = {random_component(rng), random_component(rng), random_component(rng)};
      } while (norm(dir) < 0.1);
      // Normalise without disturbing exact zeros; some rays aim at the box.
      if (u(rng) < 0.5) dir = normalized(box.center() + Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5} * 2 - origin);
      rays.add(dir, static_cast<float>(u(rng) < 0.5 ? 1.0 : 1.0 + u(rng)));
      const double p = u(rng);
      depth.push_back(p < 0.1 ? kNaN : p < 0.15 ? 0.0f : p < 0.2 ? -kInf : static_cast<float>(u(rng) * 12));
    }
    const auto out = run_all(rays, origin, box, depth, config);
    if (::testing::Test::HasFailure()) return;

    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 dir{rays.dx[i], rays.dy[i], rays.dz[i]};
      const OracleClip c = oracle_clip(origin, dir, box);
      const double tol = 1e-5 * (1 + std::fabs(c.t_in) + std::fabs(c.t_out));
      const bool valid = std::isfinite(depth[i]) && depth[i] > 0 && depth[i] >= config.min_range &&
                         depth[i] <= config.max_range;
      const double r = double(depth[i]) * rays.factor[i];
      const double s = r - (config.noise_margin + config.noise_margin_per_m * r);
      // Skip pixels whose class hinges on a near-tie that float rounding may decide either way.
      if (std::fabs(c.t_out - c.t_in) < tol || (valid && (std::fabs(s - c.t_in) < tol || std::fabs(s - c.t_out) < tol)))
        continue;
      std::uint8_t expected = kEmpty;
      if (c.t_in <= c.t_out) {
        if (!valid) {
          expected = config.invalid_is_empty ? kEmpty : kHidden;
        } else if (s <= c.t_in) {
          expected = kHidden;
        } else if (s < c.t_out) {
          expected = kSurface;
        }
      }
      ASSERT_EQ(out.cls[i], expected) << "scene " << scene << " pixel " << i;
      ++counts[expected];
      if (expected == kEmpty) {
        ASSERT_EQ(out.near_depth[i], kInf);
        continue;
      }
      if (expected == kHidden) {
        ASSERT_EQ(out.near_depth[i], 0.0f);
      } else {
        ASSERT_NEAR(out.near_depth[i], config.near_keep * s / rays.factor[i], tol);
      }
      const double t_near = expected == kHidden ? c.t_in : s;
      ASSERT_NEAR(out.t_near[i], t_near, tol) << "scene " << scene << " pixel " << i;
      ASSERT_NEAR(out.t_far[i], c.t_out, tol) << "scene " << scene << " pixel " << i;
      ASSERT_LE(out.t_near[i], out.t_far[i]);
      ASSERT_GE(out.t_near[i], 0.0f);
    }
  }
  // Every class occurs often enough to mean something (the rarest about once per scene; a
  // quarter of that is the floor, so that small case counts pass too).
  for (std::size_t c : counts) EXPECT_GT(c, static_cast<std::size_t>(scenes / 4));
}

// The windowed call (clip and range factors read in place) against the full-image call's window,
// bit for bit, over random images and windows touching every border; windows beyond the image fail.
TEST_P(ShadowInterval, WindowEqualsTheFullImageCallsWindow) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  Rays rays;
  std::vector<float> depth, part;
  ShadowIntervals full, win;
  RayBoxClip clip;
  const Aabb box = Aabb::from_min_max({-1, -1, 1}, {1.5, 1, 4});
  for (int iter = 0; iter < testing::property_cases(200); ++iter) {
    const int w = 1 + static_cast<int>(u(rng) * 40), h = 1 + static_cast<int>(u(rng) * 20);
    rays = {};
    depth.clear();
    for (int i = 0; i < w * h; ++i) {
      rays.add({u(rng) * 2 - 1, u(rng) * 2 - 1, 0.2 + u(rng)}, static_cast<float>(1.0 + u(rng) * 0.3));
      depth.push_back(u(rng) < 0.1 ? kNaN : static_cast<float>(u(rng) * 5));
    }
    const ShadowConfig config{.noise_margin = 0.03f, .near_keep = 0.97f};
    ASSERT_TRUE(clip_rays_to_box(rays.view(), {0.1, 0, 0}, box, clip));
    ASSERT_TRUE(shadow_intervals(clip, rays.factor, depth, config, full));
    const int x0 = static_cast<int>(u(rng) * w), y0 = static_cast<int>(u(rng) * h);
    const ImageWindow window{x0, y0, x0 + 1 + static_cast<int>(u(rng) * (w - x0)),
                             y0 + 1 + static_cast<int>(u(rng) * (h - y0))};
    copy_from_window<float>(depth, w, window, part);
    ASSERT_TRUE(shadow_intervals(clip, rays.factor, w, window, part, config, win)) << "iteration " << iter;
    std::vector<float> expected;
    const int n = window.shape().width;  // for the failure message
    for (auto [got, all] : {std::pair{&win.t_near, &full.t_near}, {&win.t_far, &full.t_far},
                            {&win.near_depth, &full.near_depth}}) {
      copy_from_window<float>(*all, w, window, expected);
      ASSERT_TRUE(same_bits(expected, *got, n)) << "iteration " << iter;
    }
    std::vector<std::uint8_t> expected_cls;
    copy_from_window<std::uint8_t>(full.cls, w, window, expected_cls);
    ASSERT_TRUE(same_values<std::uint8_t>(expected_cls, win.cls, n)) << "iteration " << iter;
    EXPECT_FALSE(shadow_intervals(clip, rays.factor, w, {x0, y0, w + 1, y0 + 1}, part, config, win));
    EXPECT_FALSE(shadow_intervals(clip, rays.factor, w, {x0, y0, x0 + 1, h + 1}, part, config, win));
  }
}

TEST_P(ShadowInterval, RejectBadBuffersAndDoNotAllocateAfterWarmUp) {
  Rays rays;
  for (int i = 0; i < 1000; ++i) rays.add({1, 0.001 * i, 0.5});
  const std::vector<float> depth(1000, 3.0f);
  const Aabb box = Aabb::from_min_max({1, -1, -1}, {5, 2, 3});
  ShadowIntervals out;
  RayBoxClip clip;
  EXPECT_FALSE(shadow_intervals(rays.view(), {}, box, std::span(depth).first(999), {}, out));
  PixelRays short_rays = rays.view();
  short_rays.dz = short_rays.dz.first(10);
  EXPECT_FALSE(clip_rays_to_box(short_rays, {}, box, clip));
  EXPECT_FALSE(reference::shadow_intervals(short_rays, {}, box, depth, {}, out));
  ASSERT_TRUE(clip_rays_to_box(rays.view(), {}, box, clip));
  EXPECT_FALSE(shadow_intervals(clip, std::span(rays.factor).first(3), depth, {}, out));
  ASSERT_TRUE(shadow_intervals(rays.view(), {}, box, depth, {}, out));
  const auto allocations = testing::allocation_count();
  ASSERT_TRUE(clip_rays_to_box(rays.view(), {}, box, clip));
  ASSERT_TRUE(shadow_intervals(clip, rays.factor, depth, {}, out));
  ASSERT_TRUE(shadow_intervals(rays.view(), {}, box, depth, {}, out));
  EXPECT_EQ(testing::allocation_count(), allocations);
}

}  // namespace
}  // namespace cellwatch

namespace cellwatch {
namespace {

TEST_P(ShadowInterval, ClassifyNearDepthsMatchesTheReference) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  const float values[] = {0.0f, -0.0f, kInf, std::numeric_limits<float>::quiet_NaN(), 1e-30f, 2.5f, 1e30f};
  std::vector<std::uint8_t> cls, ref;
  for (int iter = 0; iter < testing::property_cases(200); ++iter) {
    std::vector<float> near(static_cast<std::size_t>(u(rng) * 300));
    for (float& v : near) v = u(rng) < 0.5 ? values[static_cast<int>(u(rng) * 7)] : static_cast<float>(u(rng) * 9);
    ASSERT_TRUE(classify_near_depths(near, cls));
    ASSERT_TRUE(reference::classify_near_depths(near, ref));
    ASSERT_TRUE(same_values<std::uint8_t>(ref, cls, static_cast<int>(std::max<std::size_t>(near.size(), 1))));
    for (std::size_t i = 0; i < near.size(); ++i) {
      const std::uint8_t expected = near[i] == 0 ? kHidden : near[i] < kInf ? kSurface : kEmpty;
      ASSERT_EQ(cls[i], expected) << near[i];
    }
  }
  const std::vector<float> near(100, 1.0f);
  ASSERT_TRUE(classify_near_depths(near, cls));
  const auto before = testing::allocation_count();
  ASSERT_TRUE(classify_near_depths(near, cls));
  EXPECT_EQ(testing::allocation_count(), before);
}

}  // namespace
}  // namespace cellwatch
