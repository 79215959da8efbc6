#include "engine/shadow_hull_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "kernels/intersect.h"
#include "sensors/look_at.h"
#include "tests/engine/scenario_rig.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

// Range interval of a ray inside a box (oracle, double precision, independent of the builder).
bool ray_box(const Vec3& o, const Vec3& d, const Aabb& b, double& t0, double& t1) {
  t0 = 0;
  t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-300) {
      if (o[a] < b.min[a] || o[a] > b.max[a]) return false;
      continue;
    }
    double lo = (b.min[a] - o[a]) / d[a], hi = (b.max[a] - o[a]) / d[a];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  }
  return t0 <= t1;
}

struct Scene {
  Sensor sensor;
  Aabb box;
  std::vector<std::int32_t> labels;
  std::vector<float> near;  // depth value where the pixel's occupied interval starts
  PixelBox bbox;
};

Scene random_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const Aabb box = Aabb::from_center_size({u(rng) - 0.5, u(rng) - 0.5, 1 + u(rng)},
                                          {1 + 2 * u(rng), 1 + 2 * u(rng), 1 + 2 * u(rng)});
  Sensor::Config c;
  c.name = "test";
  c.width = 4 + static_cast<int>(u(rng) * 30);
  c.height = 3 + static_cast<int>(u(rng) * 24);
  c.intrinsics = Intrinsics::from_fov(c.width, c.height, 30 + 60 * u(rng), 25 + 50 * u(rng));
  c.depth_kind = u(rng) < 0.5 ? DepthKind::radial : DepthKind::planar;
  c.min_range = 0.05;
  c.max_range = 20;
  // Mostly outside the box looking at it; sometimes inside it.
  const double dist = u(rng) < 0.2 ? 0.0 : 2 + 3 * u(rng);
  const double az = 6.283 * u(rng), el = 0.2 + 1.2 * u(rng);
  const Vec3 target = box.center() + Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5} * 0.5;
  const Vec3 pos = target + dist * Vec3{std::cos(az) * std::cos(el), std::sin(az) * std::cos(el), std::sin(el)} +
                   Vec3{0.01, 0.02, 0.0};
  c.X_WS = look_at(pos, dist == 0 ? target + Vec3{1, 0.3, -0.5} : target);
  Scene s{Sensor(c), box, {}, {}, {}};
  const int w = c.width, h = c.height;
  s.labels.assign(static_cast<size_t>(w) * h, 0);
  s.near.assign(s.labels.size(), 0);
  // A random blob grown from a seed pixel whose ray meets the box.
  const double smooth = u(rng);  // 0: rough depths, 1: a smooth surface
  const double base = u(rng);
  int seeded = 0;
  for (int tries = 0; tries < 200 && !seeded; ++tries) {
    const int su = static_cast<int>(u(rng) * w), sv = static_cast<int>(u(rng) * h);
    double t0, t1;
    if (!ray_box(s.sensor.origin_W(), s.sensor.X_WS().rotate(s.sensor.ray_S(su, sv)), box, t0, t1)) continue;
    s.labels[static_cast<size_t>(sv) * w + su] = 1;
    seeded = 1;
  }
  const int grow = static_cast<int>(u(rng) * w * h);
  for (int g = 0; g < grow; ++g) {
    const int pu = static_cast<int>(u(rng) * w), pv = static_cast<int>(u(rng) * h);
    bool next = false;
    for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int qu = pu + du, qv = pv + dv;
      next = next || (qu >= 0 && qv >= 0 && qu < w && qv < h && s.labels[static_cast<size_t>(qv) * w + qu] == 1);
    }
    if (next) s.labels[static_cast<size_t>(pv) * w + pu] = 1;
  }
  // Near ranges: hidden (0), or a surface inside the box (or in front of it) along the centre ray.
  s.bbox = {w, h, -1, -1};
  for (int v = 0; v < h; ++v) {
    for (int x = 0; x < w; ++x) {
      const size_t p = static_cast<size_t>(v) * w + x;
      if (s.labels[p] != 1) continue;
      double t0, t1;
      const bool hit = ray_box(s.sensor.origin_W(), s.sensor.X_WS().rotate(s.sensor.ray_S(x, v)), box, t0, t1);
      const double frac = smooth * base + (1 - smooth) * u(rng);
      const double range = t0 + frac * (t1 - t0) * 0.99;
      s.near[p] = u(rng) < 0.05 || !hit ? 0.0f : static_cast<float>(range / s.sensor.range_factor(x, v));
      s.bbox = {std::min(s.bbox.u0, x), std::min(s.bbox.v0, v), std::max(s.bbox.u1, x), std::max(s.bbox.v1, v)};
    }
  }
  return s;
}

// Samples points of every labelled pixel's shadow inside the box: a random ray through the
// pixel's footprint, at a depth value at or beyond the pixel's, before that ray leaves the box.
void expect_shadows_inside(const Scene& s, const ConvexPolytope& hull, std::mt19937_64& rng, int per_pixel) {
  std::uniform_real_distribution<double> u(0, 1);
  const Sensor& sensor = s.sensor;
  int outside = 0, checked = 0;
  double worst = 0;
  for (int v = s.bbox.v0; v <= s.bbox.v1; ++v) {
    for (int x = s.bbox.u0; x <= s.bbox.u1; ++x) {
      const size_t p = static_cast<size_t>(v) * sensor.width() + x;
      if (s.labels[p] != 1) continue;
      const double depth = s.near[p];
      for (int k = 0; k < per_pixel; ++k) {
        // Footprint corners included.
        const double fx = x - 0.5 + (k < 4 ? (k & 1) : u(rng)), fy = v - 0.5 + (k < 4 ? (k >> 1) : u(rng));
        const Vec3 dir = sensor.X_WS().rotate(sensor.ray_S(fx, fy));
        double t0, t1;
        if (!ray_box(sensor.origin_W(), dir, s.box, t0, t1)) continue;
        const double from = std::max(t0, depth * sensor.range_factor(fx, fy));
        if (from > t1) continue;
        const double t = k % 3 == 0 ? t1 : from + u(rng) * (t1 - from);
        const Vec3 q = sensor.origin_W() + t * dir;
        const double d = hull.max_plane_distance(q);
        ++checked;
        if (d > 1e-6) {
          ++outside;
          worst = std::max(worst, d);
        }
      }
    }
  }
  EXPECT_EQ(outside, 0) << "of " << checked << " shadow points, worst " << worst << " m outside";
}

TEST(ShadowHullBuilder, HullContainsEveryPixelShadowAndReductionKeepsTheHull) {
  auto rng = testing::test_rng();
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    const Scene s = random_scene(rng);
    if (s.bbox.u1 < 0) continue;
    ShadowHullBuilder full(s.sensor, s.box, {.reduce_points = false});
    ShadowHullBuilder reduced(s.sensor, s.box, {.reduce_points = true});
    ConvexPolytope a, b;
    const HullStatus sa = full.build(s.labels.data(), s.near.data(), 1, s.bbox, a);
    const HullStatus sb = reduced.build(s.labels.data(), s.near.data(), 1, s.bbox, b);
    ASSERT_TRUE(sa == HullStatus::ok || sa == HullStatus::thickened) << to_string(sa);
    ASSERT_TRUE(sb == HullStatus::ok || sb == HullStatus::thickened) << to_string(sb);
    EXPECT_LE(reduced.last_point_count(), full.last_point_count());
    expect_shadows_inside(s, a, rng, 12);
    expect_shadows_inside(s, b, rng, 12);
    // Exact reduction: the same hull (within the documented epsilon).
    EXPECT_NEAR(b.volume(), a.volume(), 1e-6 * std::max(1.0, a.volume())) << "iteration " << iter;
  }
}

TEST(ShadowHullBuilder, FlatWallReducesToItsOutlineAndIsExact) {
  // A planar sensor 3 m in front of a wall-like box face, looking along +x at a segment of pixels
  // that all see the plane x = 0 (the box's near face): hull = the pyramid frustum behind it.
  Sensor::Config c;
  c.name = "wall";
  c.width = 40;
  c.height = 30;
  c.intrinsics = Intrinsics::from_fov(40, 30, 40, 30);
  c.depth_kind = DepthKind::planar;
  c.min_range = 0.1;
  c.max_range = 10;
  c.X_WS = look_at({-3, 0, 0}, {0, 0, 0});
  const Sensor sensor(c);
  const Aabb box = Aabb::from_min_max({-1, -5, -5}, {2, 5, 5});
  std::vector<std::int32_t> labels(40 * 30, 0);
  std::vector<float> near(labels.size(), 0);
  const PixelBox pb{10, 5, 29, 24};
  for (int v = pb.v0; v <= pb.v1; ++v)
    for (int u = pb.u0; u <= pb.u1; ++u) {
      labels[v * 40 + u] = 1;
      near[v * 40 + u] = 3.0f;  // plane x = 0: planar depth 3
    }
  ShadowHullBuilder builder(sensor, box, {});
  ConvexPolytope hull;
  ASSERT_EQ(builder.build(labels.data(), near.data(), 1, pb, hull), HullStatus::ok);
  EXPECT_EQ(builder.last_near_count_before_reduction(), 21 * 21);
  // Only the 4 corners of the outline are vertices of a planar patch; the reduction keeps at
  // least those and at most the outline.
  EXPECT_LE(builder.last_point_count() - 4, 4 * 21);
  // Exact volume: frustum of the pyramid over the footprint [9.5, 29.5] x [4.5, 24.5] between
  // depth 3 (x = 0) and depth 5 (x = 2, the box's far face).
  const double fx = sensor.intrinsics().fx, fy = sensor.intrinsics().fy;
  const double ax = 20 / fx, ay = 20 / fy;  // footprint extent per metre of depth
  const double expected = ax * ay * (std::pow(5.0, 3) - std::pow(3.0, 3)) / 3;
  EXPECT_NEAR(hull.volume(), expected, 1e-6 * expected);
}

// The builder's own hull (kernels/quick_hull.h) against qhull (convex_hull) on the same points:
// a valid polytope holding every point exactly, never smaller than qhull's hull and larger by
// round-off at most. Collects the worst relative volume excess and the point counts.
struct OracleStats {
  const char* what;
  double worst_excess = 0;
  long hulls = 0, points = 0, max_points = 0;
  ~OracleStats() {
    if (hulls)
      std::printf("[ own hull ] %s: %ld hulls, %.1f points on average (max %ld), volume at most %.3g relative above qhull's\n",
                  what, hulls, static_cast<double>(points) / hulls, max_points, worst_excess);
  }
};

void expect_same_as_qhull(const ShadowHullBuilder& builder, const ConvexPolytope& own, HullStatus status, OracleStats& stats) {
  const auto points = builder.last_points();
  ConvexPolytope oracle;
  const HullStatus expected = convex_hull(points, oracle);
  ASSERT_EQ(status, expected);
  EXPECT_EQ(builder.qhull_fallbacks(), 0);
  if (status != HullStatus::ok) return;  // thickened: the same shared code (kernels/degenerate_hull.h)
  Aabb b;
  for (const Vec3& p : points) b.extend(p);
  const double scale = std::max(norm(b.size()), norm(b.center()));
  ASSERT_EQ(own.validate(1e-11 * scale), "");
  double outside = -1;
  for (const Vec3& p : points) outside = std::max(outside, own.max_plane_distance(p));
  EXPECT_LE(outside, 0.0);
  const double slack = 1e-9 * oracle.volume() + 1e-15 * scale * scale * scale;
  EXPECT_GE(own.volume(), oracle.volume() - slack);
  EXPECT_LE(own.volume(), oracle.volume() + slack);
  stats.worst_excess = std::max(stats.worst_excess, own.volume() / oracle.volume() - 1);
  ++stats.hulls;
  stats.points += static_cast<long>(points.size());
  stats.max_points = std::max(stats.max_points, static_cast<long>(points.size()));
}

TEST(ShadowHullBuilder, OwnHullMatchesQhullOnRandomSegments) {
  auto rng = testing::test_rng();
  OracleStats stats{"random segments"};
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    const Scene s = random_scene(rng);
    if (s.bbox.u1 < 0) continue;
    for (const bool reduce : {false, true}) {
      ShadowHullBuilder builder(s.sensor, s.box, {.reduce_points = reduce});
      ConvexPolytope hull;
      const HullStatus status = builder.build(s.labels.data(), s.near.data(), 1, s.bbox, hull);
      expect_same_as_qhull(builder, hull, status, stats);
    }
    if (::testing::Test::HasFailure()) break;
  }
}

// The pixel box of each of `count` segments of a label image.
std::vector<PixelBox> segment_boxes(const Sensor& sensor, std::span<const std::int32_t> labels, size_t count) {
  std::vector<PixelBox> boxes(count, PixelBox{sensor.width(), sensor.height(), -1, -1});
  for (int v = 0; v < sensor.height(); ++v)
    for (int u = 0; u < sensor.width(); ++u) {
      const int l = labels[static_cast<size_t>(v) * sensor.width() + u];
      if (l < 1 || l > static_cast<int>(count)) continue;
      PixelBox& b = boxes[l - 1];
      b = {std::min(b.u0, u), std::min(b.v0, v), std::max(b.u1, u), std::max(b.v1, v)};
    }
  return boxes;
}

// Every segment of every sensor in `frame_count` frames of the paper cell (noisy, through the
// engine), rebuilt from the engine's labels and near depths by a builder with the engine's hull
// configuration (with `block` when > 0): check(builder, engine's hull, rebuilt hull, status, sensor,
// the bounds the engine clips hulls to).
// The segment a check is called for (for checks that build it again, another way).
struct PaperCellSegment {
  const Sensor* sensor = nullptr;
  const std::int32_t* labels = nullptr;
  const float* near_depth = nullptr;
  std::int32_t label = 0;
  PixelBox box;
};

template <class Check>
void for_each_paper_cell_segment(int frame_count, int block, const Check& check, PaperCellSegment* current = nullptr) {
  testing::ScenarioRig rig("scenarios/paper_cell.yaml");
  const Engine& engine = rig.engine;
  const int n = static_cast<int>(engine.sensors().size());
  std::vector<std::optional<ShadowHullBuilder>> builders(n);
  for (int i = 0; i < n; ++i) {
    const auto& stages = rig.sc.engine.sensor_stages;
    ShadowHullBuilder::Config c = (stages.size() == 1 ? stages[0] : stages[i]).hull;
    if (block > 0) c.block = block;
    // The engine's stages clip to S's bounding box.
    builders[i].emplace(engine.sensors()[i], engine.surveilled_bounds(), c);
  }
  for (int k = 0; k < frame_count; ++k) {
    rig.cycle(k * (rig.sc.cell.run.frames / frame_count), true);
    for (int i = 0; i < n; ++i) {
      const auto labels = engine.labels(i);
      const auto hulls = engine.hulls(i);
      const std::vector<PixelBox> boxes = segment_boxes(engine.sensors()[i], labels, hulls.size());
      for (size_t h = 0; h < hulls.size(); ++h) {
        if (boxes[h].u1 < 0) continue;
        ConvexPolytope hull;
        const HullStatus status = builders[i]->build(labels.data(), engine.near_depth(i).data(),
                                                     static_cast<std::int32_t>(h + 1), boxes[h], hull);
        if (current != nullptr)
          *current = {&engine.sensors()[i], labels.data(), engine.near_depth(i).data(),
                      static_cast<std::int32_t>(h + 1), boxes[h]};
        check(*builders[i], hulls[h].polytope, hull, status, i, engine.surveilled_bounds());
      }
    }
    if (::testing::Test::HasFailure()) break;
  }
}

// Real segments: the paper cell's frames (noisy) through the engine; every segment of every
// sensor rebuilt from the engine's labels and near depths, compared with the engine's own hull and
// with qhull on the same points.
TEST(ShadowHullBuilder, OwnHullMatchesQhullOnPaperCellSegments) {
  OracleStats stats{"paper cell segments"};
  const int frame_count = testing::property_cases(60);
  for_each_paper_cell_segment(frame_count, 0, [&](const ShadowHullBuilder& builder, const ConvexPolytope& engine_hull,
                                                  const ConvexPolytope& hull, HullStatus status, int i, const Aabb&) {
    EXPECT_NEAR(hull.volume(), engine_hull.volume(), 1e-12 * std::max(1.0, hull.volume())) << "sensor " << i;
    expect_same_as_qhull(builder, hull, status, stats);
  });
  EXPECT_GT(stats.hulls, frame_count);
}

// Min-pooled blocks: the pooled hull holds every pixel's shadow and, inside the clip box (what
// fusion keeps of a hull), the unpooled hull; its own hull agrees with qhull on its points.
// The part of p inside the box: p clipped by the box's planes, so its vertices are p's own or
// points on p's edges (intersect() would clip the smaller of the two, and the box's vertices cut
// by p's planes may lie up to 1.5 clip tolerances outside p).
bool part_in_box(const ConvexPolytope& p, const Aabb& box, ConvexPolytope& out) {
  out = p;
  PolytopeClipper clipper;
  return clipper.clip(out, box);
}

void expect_contains(const ConvexPolytope& outer, const ConvexPolytope& inner, const Aabb& box, const char* what) {
  ConvexPolytope in_box;
  if (!part_in_box(inner, box, in_box)) return;
  const double scale = std::max(1.0, std::max(norm(box.size()), norm(box.center())));
  double outside = -1;
  for (const Vec3& p : in_box.vertices()) outside = std::max(outside, outer.max_plane_distance(p));
  EXPECT_LE(outside, 1e-9 * scale) << what;
}

TEST(ShadowHullBuilderPooled, ContainsEveryPixelShadowAndTheUnpooledHull) {
  auto rng = testing::test_rng();
  OracleStats stats{"pooled random segments"};
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    const Scene s = random_scene(rng);
    if (s.bbox.u1 < 0) continue;
    ShadowHullBuilder exact(s.sensor, s.box, {.block = 1});
    ConvexPolytope a;
    const HullStatus sa = exact.build(s.labels.data(), s.near.data(), 1, s.bbox, a);
    ASSERT_TRUE(sa == HullStatus::ok || sa == HullStatus::thickened) << to_string(sa);
    for (const int k : {2, 3, 4}) {
      ShadowHullBuilder pooled(s.sensor, s.box, {.block = k});
      ASSERT_EQ(pooled.block(), k);
      ConvexPolytope b;
      const HullStatus sb = pooled.build(s.labels.data(), s.near.data(), 1, s.bbox, b);
      ASSERT_TRUE(sb == HullStatus::ok || sb == HullStatus::thickened) << to_string(sb);
      EXPECT_LE(pooled.last_near_count_before_reduction(), exact.last_near_count_before_reduction());
      expect_shadows_inside(s, b, rng, 12);
      expect_contains(b, a, s.box, "pooled hull misses a vertex of the exact one");
      expect_same_as_qhull(pooled, b, sb, stats);
    }
    if (::testing::Test::HasFailure()) break;
  }
}

// Real segments: the exact reduction (rows, columns) keeps the hull. qhull's hull of every
// near and far point, unreduced, is the oracle: the own hull of the reduced points has its volume
// (within the reduction's epsilon) and holds every one of those points.
TEST(ShadowHullBuilder, ReductionKeepsQhullsHullOfAllPointsOnPaperCellSegments) {
  PaperCellSegment seg;
  std::vector<std::optional<ShadowHullBuilder>> unreduced;
  long hulls = 0, reduced_points = 0, all_points = 0;
  const int frame_count = testing::property_cases(15);
  for_each_paper_cell_segment(
      frame_count, 0,
      [&](const ShadowHullBuilder& builder, const ConvexPolytope&, const ConvexPolytope& hull, HullStatus status, int i,
          const Aabb& bounds) {
        if (unreduced.size() <= static_cast<size_t>(i)) unreduced.resize(i + 1);
        if (!unreduced[i]) unreduced[i].emplace(*seg.sensor, bounds, ShadowHullBuilder::Config{.reduce_points = false});
        ConvexPolytope own_all, oracle;
        unreduced[i]->build(seg.labels, seg.near_depth, seg.label, seg.box, own_all);
        const auto points = unreduced[i]->last_points();
        const HullStatus expected = convex_hull(points, oracle);
        if (status != HullStatus::ok || expected != HullStatus::ok) {
          EXPECT_EQ(status, expected) << "sensor " << i;
          return;
        }
        const double slack = 1e-6 * std::max(1.0, oracle.volume());
        EXPECT_NEAR(hull.volume(), oracle.volume(), slack) << "sensor " << i;
        double outside = 0;
        for (const Vec3& p : points) outside = std::max(outside, hull.max_plane_distance(p));
        EXPECT_LE(outside, 1e-6) << "sensor " << i;  // the reduction's epsilon is 1e-7 m
        ++hulls;
        reduced_points += builder.last_point_count();
        all_points += static_cast<long>(points.size());
      },
      &seg);
  EXPECT_GT(hulls, frame_count);
  std::printf("[ reduction ] paper cell segments: %ld hulls, %.1f of %.1f points kept on average\n", hulls,
              static_cast<double>(reduced_points) / std::max(hulls, 1L), static_cast<double>(all_points) / std::max(hulls, 1L));
}

// Slack (the known hulls' fewer near points): the hull holds the exact hull, so every pixel's
// shadow, and lies in the exact hull of the near depths less the pull (up to the float rounding
// of those depths), with no more points than the exact reduction keeps.
void expect_slack_hull_between(const Sensor& sensor, const Aabb& box, const std::int32_t* labels, const float* near,
                               std::int32_t label, const PixelBox& bbox, double pull, long& points, long& exact_points) {
  ShadowHullBuilder builder(sensor, box, {});
  ConvexPolytope exact, loose, pulled;
  const HullStatus se = builder.build(labels, near, label, bbox, exact);
  exact_points += builder.last_point_count();
  const HullStatus sl = builder.build(labels, near, label, bbox, loose, pull);
  points += builder.last_point_count();
  ASSERT_TRUE(se == HullStatus::ok || se == HullStatus::thickened) << to_string(se);
  ASSERT_TRUE(sl == HullStatus::ok || sl == HullStatus::thickened) << to_string(sl);
  std::vector<float> nearer(near, near + static_cast<size_t>(sensor.width()) * sensor.height());
  for (float& d : nearer) d = d > 0 ? std::max(0.0f, static_cast<float>(d - pull)) : d;
  ASSERT_TRUE(builder.build(labels, nearer.data(), label, bbox, pulled) != HullStatus::failed);
  expect_contains(loose, exact, box, "the slack hull misses a vertex of the exact one");
  ConvexPolytope in_box;
  if (!part_in_box(loose, box, in_box)) return;
  double outside = -1;
  for (const Vec3& p : in_box.vertices()) outside = std::max(outside, pulled.max_plane_distance(p));
  EXPECT_LE(outside, 1e-6) << "the slack hull reaches beyond the exact hull of the pulled depths";
}

TEST(ShadowHullBuilder, SlackHullHoldsTheExactHullAndLiesInTheOneOfPulledDepths) {
  auto rng = testing::test_rng();
  long points = 0, exact_points = 0;
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    const Scene s = random_scene(rng);
    if (s.bbox.u1 < 0) continue;
    for (const double pull : {0.002, 0.01, 0.06})
      expect_slack_hull_between(s.sensor, s.box, s.labels.data(), s.near.data(), 1, s.bbox, pull, points, exact_points);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_LT(points, exact_points);  // it drops points
}

// The same on the paper cell's real segments (the robot's curved links among them), at the
// engine's hull configuration.
TEST(ShadowHullBuilder, SlackHullHoldsTheExactHullOnPaperCellSegments) {
  PaperCellSegment seg;
  long points = 0, exact_points = 0, hulls = 0;
  const int frame_count = testing::property_cases(15);
  for_each_paper_cell_segment(
      frame_count, 0,
      [&](const ShadowHullBuilder&, const ConvexPolytope&, const ConvexPolytope&, HullStatus, int, const Aabb& bounds) {
        expect_slack_hull_between(*seg.sensor, bounds, seg.labels, seg.near_depth, seg.label, seg.box, 0.004, points,
                                  exact_points);
        ++hulls;
      },
      &seg);
  EXPECT_GT(hulls, frame_count);
  EXPECT_LT(points, exact_points);
  std::printf("[ pull 4 mm ] paper cell segments: %ld hulls, %.1f instead of %.1f points on average\n", hulls,
              static_cast<double>(points) / std::max(hulls, 1L), static_cast<double>(exact_points) / std::max(hulls, 1L));
}

TEST(ShadowHullBuilderPooled, ContainsTheUnpooledHullOnPaperCellSegments) {
  OracleStats stats{"pooled paper cell segments"};
  const int frame_count = testing::property_cases(30);
  for_each_paper_cell_segment(frame_count, 4, [&](const ShadowHullBuilder& builder, const ConvexPolytope& engine_hull,
                                                  const ConvexPolytope& hull, HullStatus status, int,
                                                  const Aabb& bounds) {
    expect_contains(hull, engine_hull, bounds, "pooled hull misses a vertex of the engine's");
    expect_same_as_qhull(builder, hull, status, stats);
  });
  EXPECT_GT(stats.hulls, frame_count);
}

TEST(ShadowHullBuilder, NoAllocationAfterWarmUp) {
  auto rng = testing::test_rng();
  std::vector<Scene> scenes;
  while (scenes.size() < 20) {
    Scene s = random_scene(rng);
    if (s.bbox.u1 >= 0) scenes.push_back(std::move(s));
  }
  // One builder per scene (the sensor is part of the builder), each warmed up once.
  std::vector<std::optional<ShadowHullBuilder>> builders(scenes.size());
  ConvexPolytope hull;
  for (size_t i = 0; i < scenes.size(); ++i) {
    builders[i].emplace(scenes[i].sensor, scenes[i].box, ShadowHullBuilder::Config{});
    builders[i]->build(scenes[i].labels.data(), scenes[i].near.data(), 1, scenes[i].bbox, hull);
  }
  const auto before = testing::allocation_count();
  for (int round = 0; round < 3; ++round)
    for (size_t i = 0; i < scenes.size(); ++i)
      builders[i]->build(scenes[i].labels.data(), scenes[i].near.data(), 1, scenes[i].bbox, hull);
  EXPECT_EQ(testing::allocation_count(), before);
}

}  // namespace
}  // namespace cellwatch
