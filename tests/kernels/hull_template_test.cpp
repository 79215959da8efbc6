// Hull templates: a recorded hull's structure refitted over moved points is accepted only when it
// is the hull of the moved points, checked against qhull as the oracle.
#include "kernels/hull_template.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "kernels/quick_hull.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/hull_checks.h"
#include "tests/kernels/polytope_oracles.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::Rng;
using testing::uniform;

// Two copies of a random convex body's vertices (a link at two poses of a sweep), the second
// moved by a rotation of up to `turn` rad and a translation of up to `shift`.
std::vector<Vec3> two_poses(Rng& rng, double turn, double shift) {
  const ConvexPolytope body = testing::random_polytope(rng, {1.0, -0.5, 0.8}, 0.4);
  std::vector<Vec3> points(body.vertices().begin(), body.vertices().end());
  const Vec3 axis = testing::uniform_on_sphere(rng);
  const Mat3 R = Mat3::from_axis_angle(axis, uniform(rng, -turn, turn));
  const Vec3 t = shift * testing::uniform_on_sphere(rng);
  const Vec3 c = body.centroid();
  for (const Vec3& v : body.vertices()) points.push_back(R * (v - c) + c + t);
  return points;
}

// The same points moved rigidly by a little (rotation about a random axis, translation).
void move(Rng& rng, std::vector<Vec3>& points, double turn, double shift) {
  const Mat3 R = Mat3::from_axis_angle(testing::uniform_on_sphere(rng), uniform(rng, -turn, turn));
  const Vec3 t = shift * testing::uniform_on_sphere(rng);
  const size_t half = points.size() / 2;  // only the second pose moves: the hull's shape changes
  for (size_t i = half; i < points.size(); ++i) points[i] = R * points[i] + t;
}

TEST(HullTemplate, CertifiedRefitsOfMovedPointsAreTheirHull) {
  // Moves from imperceptible to large: the small ones mostly keep the structure (and must be
  // certified), the large ones mostly change it (and must be refused); whatever is certified is
  // compared with qhull.
  QuickHull quick;
  HullTemplate reuse;
  HullTemplate::Columns columns;
  ConvexPolytope hull, refit;
  int certified[3] = {}, tried[3] = {};
  const double sizes[3] = {1e-7, 1e-3, 0.2};
  for (int c = 0; c < testing::property_cases(600); ++c) {
    SCOPED_TRACE(testing::case_label(c));
    auto rng = testing::case_rng(c);
    std::vector<Vec3> points = two_poses(rng, 0.3, 0.1);
    ASSERT_EQ(quick.build(points, hull), HullStatus::ok);
    ASSERT_TRUE(reuse.record(points, hull));
    const int level = c % 3;
    move(rng, points, sizes[level], sizes[level]);
    ++tried[level];
    if (!reuse.refit(points, refit, columns)) continue;
    ++certified[level];
    testing::expect_is_the_hull(refit, points);
    if (HasFailure()) return;
  }
  std::printf("[ template ] certified %d/%d tiny, %d/%d small, %d/%d large moves\n", certified[0], tried[0],
              certified[1], tried[1], certified[2], tried[2]);
  EXPECT_GE(certified[0], tried[0] * 9 / 10);
  EXPECT_LT(certified[2], tried[2]);
}

TEST(HullTemplate, AStructureOfOtherPointsIsRefused) {
  // Another body's hull with as many points: refused, or (by chance the same structure) the hull.
  QuickHull quick;
  HullTemplate reuse;
  HullTemplate::Columns columns;
  ConvexPolytope hull, refit;
  int certified = 0, cases = 0;
  for (int c = 0; c < testing::property_cases(300); ++c) {
    SCOPED_TRACE(testing::case_label(c));
    auto rng = testing::case_rng(c);
    const std::vector<Vec3> a = testing::sphere_cloud(rng, 60, {0, 0, 0}, 1.0);
    std::vector<Vec3> b = testing::sphere_cloud(rng, 60, {0.2, 0, 0}, 1.5);
    ASSERT_EQ(quick.build(a, hull), HullStatus::ok);
    ASSERT_TRUE(reuse.record(a, hull));
    ++cases;
    if (!reuse.refit(b, refit, columns)) continue;
    ++certified;
    testing::expect_is_the_hull(refit, b);
    if (HasFailure()) return;
  }
  EXPECT_LT(certified, cases);
  // A different point count, or nothing recorded: never a refit.
  std::vector<Vec3> fewer(hull.vertices().begin(), hull.vertices().end() - 1);
  EXPECT_FALSE(reuse.refit(fewer, refit, columns));
  HullTemplate none;
  EXPECT_FALSE(none.refit(fewer, refit, columns));
  // A hull whose vertices are not among the points cannot be recorded.
  EXPECT_FALSE(none.record(fewer, ConvexPolytope::box(Aabb::from_min_max({5, 5, 5}, {6, 6, 6}))));
  EXPECT_TRUE(none.empty());
}

TEST(HullTemplate, RefitDoesNotAllocateOnceWarm) {
  auto rng = testing::test_rng();
  std::vector<Vec3> points = two_poses(rng, 0.2, 0.05);
  QuickHull quick;
  HullTemplate reuse;
  HullTemplate::Columns columns;
  ConvexPolytope hull, refit;
  ASSERT_EQ(quick.build(points, hull), HullStatus::ok);
  ASSERT_TRUE(reuse.record(points, hull));
  ASSERT_TRUE(reuse.refit(points, refit, columns));  // warm-up: the output's capacity
  const std::uint64_t before = testing::allocation_count();
  for (int i = 0; i < 20; ++i) {
    move(rng, points, 1e-9, 1e-9);
    reuse.refit(points, refit, columns);
  }
  EXPECT_EQ(testing::allocation_count(), before);
}

}  // namespace
}  // namespace cellwatch
