#include "engine/voxel_occupancy.h"

#include <gtest/gtest.h>

#include "engine/fusion.h"
#include "engine/sensor_stage.h"
#include "sensors/surveilled_space.h"
#include "tests/engine/scene_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {


ShadowHull rotated_box(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  ShadowHull h;
  h.polytope = ConvexPolytope::box(Pose::from_rpy({u(rng) * 2, u(rng) * 2, u(rng) * 2}, {6 * u(rng), 6 * u(rng), 6 * u(rng)}),
                                   {0.05 + u(rng), 0.05 + u(rng), 0.05 + u(rng)});
  return h;
}

// The grid of the random-hull tests: 10 cm voxels over a box whose y extent is no whole number of
// them (a partial last row).
constexpr double kVoxel = 0.1;
const Aabb kBounds = Aabb::from_min_max({0, 0, 0}, {2, 2.05, 1.5});

TEST(VoxelOccupancy, MarksEveryVoxelAHullMeetsAndNoFarOne) {
  // Oracle: point containment. A voxel whose centre lies in the hull is marked; every sampled
  // point of the hull lies in a marked voxel; a voxel farther from the hull than its half
  // diagonal is not marked.
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  const double v = kVoxel;
  const Aabb bounds = kBounds;
  VoxelOccupancy grid({.voxel = v});
  for (int iter = 0; iter < testing::property_cases(100); ++iter) {
    std::vector<ShadowHull> hulls = {rotated_box(rng), rotated_box(rng)};
    grid.reset(bounds, 1);
    grid.mark(0, hulls);
    grid.combine();
    for (int s = 0; s < 2000; ++s) {
      const Vec3 p = bounds.min + Vec3{u(rng) * 2, u(rng) * 2.05, u(rng) * 1.5};
      // The centre of p's voxel, and the distance from it to the nearest hull.
      const Vec3 c{(std::floor(p.x / v) + 0.5) * v, (std::floor(p.y / v) + 0.5) * v, (std::floor(p.z / v) + 0.5) * v};
      double d = INFINITY;
      bool inside = false;
      for (const ShadowHull& h : hulls) {
        inside = inside || h.polytope.contains(p, 0);
        d = std::min(d, h.polytope.max_plane_distance(c));
      }
      if (inside) {
        EXPECT_TRUE(grid.marked(p)) << iter;
      }
      if (d <= 0) {
        EXPECT_TRUE(grid.marked(c)) << iter;
      }
      // A plane farther from the centre than the half diagonal has the whole voxel outside.
      if (d > std::sqrt(3.0) * v / 2 + 1e-6) {
        EXPECT_FALSE(grid.marked(c)) << iter;
      }
    }
  }
}

TEST(VoxelOccupancy, EveryBoundaryPointOfAHullLiesInAMarkedVoxel) {
  // The marks skip rows by the hull's z-range per voxel column (its edges clipped to the column's
  // y-slab): vertices, edge and face points - also exactly on voxel faces (grid-aligned boxes) -
  // must still land in marked voxels, as must points within the slack outside.
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  const double v = kVoxel;
  const Aabb bounds = kBounds;
  VoxelOccupancy grid({.voxel = v});
  for (int iter = 0; iter < testing::property_cases(200); ++iter) {
    ShadowHull h;
    if (iter % 2) {
      h.polytope = ConvexPolytope::box(Pose::from_rpy({u(rng) * 2, u(rng) * 2, u(rng) * 2}, {2 * u(rng), 2 * u(rng), 1.5 * u(rng)}),
                                       {0.02 + 0.5 * u(rng), 0.02 + 0.5 * u(rng), 0.02 + 0.5 * u(rng)});
    } else {  // on the grid: faces on voxel faces
      const Vec3 lo{v * std::floor(u(rng) * 15), v * std::floor(u(rng) * 15), v * std::floor(u(rng) * 10)};
      const Vec3 size{v * (1 + std::floor(u(rng) * 5)), v * (1 + std::floor(u(rng) * 5)), v * (1 + std::floor(u(rng) * 5))};
      h.polytope = ConvexPolytope::box(Aabb::from_min_max(lo, lo + size));
    }
    grid.reset(bounds, 1);
    grid.mark(0, std::span<const ShadowHull>(&h, 1));
    const ConvexPolytope& P = h.polytope;
    auto in_grid = [&](const Vec3& p) { return bounds.contains(p); };
    for (const Vec3& p : P.vertices())
      if (in_grid(p)) {
          EXPECT_TRUE(grid.marked(0, p)) << "vertex, iteration " << iter;
        }
    for (int f = 0; f < P.face_count(); ++f) {
      const auto face = P.face(f);
      for (int s = 0; s < 20; ++s) {
        const double a = u(rng), b = u(rng) * (1 - a);
        const Vec3& p0 = P.vertices()[face[0]];
        const Vec3& p1 = P.vertices()[face[1 + s % (face.size() - 2)]];
        const Vec3& p2 = P.vertices()[face[2 + s % (face.size() - 2)]];
        const Vec3 q = p0 + a * (p1 - p0) + b * (p2 - p0);
        if (in_grid(q)) {
          EXPECT_TRUE(grid.marked(0, q)) << "face point, iteration " << iter;
        }
        const Vec3 e = p0 + a * (p1 - p0);  // on an edge
        if (in_grid(e)) {
          EXPECT_TRUE(grid.marked(0, e)) << "edge point, iteration " << iter;
        }
        const Vec3 out = q + P.plane(f).normal * 5e-8;  // within the slack
        if (in_grid(out)) {
          EXPECT_TRUE(grid.marked(0, out)) << "slack point, iteration " << iter;
        }
      }
    }
  }
}

TEST(VoxelOccupancy, AndOverSensorsAndBoxQueries) {
  VoxelOccupancy grid({.voxel = 0.1});
  grid.reset(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}), 2);
  ShadowHull a, b;
  a.polytope = ConvexPolytope::box(Aabb::from_min_max({0.05, 0.05, 0.05}, {0.55, 0.95, 0.95}));
  b.polytope = ConvexPolytope::box(Aabb::from_min_max({0.45, 0.05, 0.05}, {0.95, 0.35, 0.95}));
  grid.mark(0, std::span<const ShadowHull>(&a, 1));
  grid.mark(1, std::span<const ShadowHull>(&b, 1));
  grid.combine();
  EXPECT_TRUE(grid.marked(0, {0.2, 0.8, 0.5}));
  EXPECT_FALSE(grid.marked({0.2, 0.8, 0.5}));  // only sensor 0
  EXPECT_TRUE(grid.marked({0.5, 0.2, 0.5}));   // both
  EXPECT_EQ(grid.marked_count(), 2 * 4 * 10);  // x voxels 4..5, y 0..3, every z
  {  // The next cycle starts unmarked: the marks of the last one do not add up.
    VoxelOccupancy next = grid;
    next.clear(0);
    next.mark(0, std::span<const ShadowHull>(&b, 1));
    next.clear(1);
    next.mark(1, std::span<const ShadowHull>(&a, 1));
    next.combine();
    EXPECT_FALSE(next.marked(0, {0.2, 0.8, 0.5}));
    EXPECT_EQ(next.marked_count(), 2 * 4 * 10);
    next.clear(1);
    next.combine();
    EXPECT_EQ(next.marked_count(), 0);
  }
  EXPECT_FALSE(grid.any_marked(Aabb::from_min_max({0.05, 0.5, 0.1}, {0.3, 0.9, 0.9})));
  EXPECT_TRUE(grid.any_marked(Aabb::from_min_max({0.05, 0.05, 0.1}, {0.45, 0.9, 0.9})));
  const Aabb m = grid.marked_bounds(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  EXPECT_NEAR(m.min.x, 0.4, 1e-12);
  EXPECT_NEAR(m.max.x, 0.6, 1e-12);
  EXPECT_NEAR(m.max.y, 0.4, 1e-12);
  EXPECT_TRUE(grid.marked_bounds(Aabb::from_min_max({0, 0.6, 0}, {0.3, 1, 1})).empty());
}

TEST(VoxelOccupancy, NoTruePointAndNoFusedVertexInAnUnmarkedVoxel) {
  // Ground truth: random noise-free cells with 1-8 sensors. Every true point inside S lies in a
  // voxel marked by every sensor; so does every vertex of every fused object; and fusion with the
  // voxel layer keeps every tuple whose intersection holds a true point.
  auto rng = testing::test_rng();
  SensorStage::Config config;
  config.noise_margin = 0;
  long checked = 0;
  int scenes = 0;
  for (int iter = 0; iter < testing::property_cases(150); ++iter) {
    testing::RandomCell cell = testing::random_cell(rng);
    SurveilledSpace space(cell.sensors, cell.clip_box);
    if (space.polytope().empty()) continue;
    ++scenes;
    const int n = static_cast<int>(cell.sensors.size());
    std::vector<std::unique_ptr<SensorStage>> stages;
    std::vector<SensorStage::Output> outputs(n);
    std::vector<std::span<const ShadowHull>> views;
    VoxelOccupancy grid({.voxel = 0.05});
    grid.reset(space.bounds(), n);
    for (int i = 0; i < n; ++i) {
      stages.push_back(std::make_unique<SensorStage>(cell.sensors[i], i, space.bounds(), config));
      ASSERT_EQ(stages[i]->run({cell.depth[i].pixels, {}, {}}, outputs[i]), SensorStage::Status::ok);
      views.push_back(outputs[i].hulls.items());
      grid.mark(i, views.back());
    }
    grid.combine();
    Fusion fusion({});
    ReusableList<FusedObject> fused;
    fusion.fuse(views, space.polytope(), fused, nullptr, Fusion::kAllLinks, &grid);
    for (const FusedObject& o : fused)
      for (const Vec3& p : o.polytope.vertices()) ASSERT_TRUE(grid.marked(p)) << "scene " << iter << ": a fused vertex";
    std::vector<Vec3> samples;
    for (const auto& object : cell.objects) {
      if (testing::width_in_footprints(cell, object) < testing::kDetectionCapability) continue;
      samples.clear();
      object.shape.sample_interior(rng, 200, samples);
      for (const Vec3& p_O : samples) {
        const Vec3 p = object.X_WO * p_O;
        if (!space.polytope().contains(p, -1e-6)) continue;
        ++checked;
        ASSERT_TRUE(grid.marked(p)) << "scene " << iter << ": true point (" << p.x << ", " << p.y << ", " << p.z
                                    << ") in an unmarked voxel";
        bool covered = false;
        for (const FusedObject& o : fused) covered = covered || o.polytope.contains(p, 1e-6);
        ASSERT_TRUE(covered) << "scene " << iter << ": the voxel layer pruned a true point's tuple";
      }
    }
  }
  EXPECT_GT(scenes, testing::property_cases(150) / 2);
  EXPECT_GT(checked, 50L * scenes);
}

}  // namespace
}  // namespace cellwatch
