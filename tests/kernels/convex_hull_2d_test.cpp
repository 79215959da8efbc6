#include "kernels/convex_hull_2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tests/kernels/allocation_counter.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

double turn(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// The hull's defining properties, checked against every input point: its vertices are input
// points, it turns strictly left at every vertex (counter-clockwise, no collinear vertex), and no
// input point lies to the right of any edge. Together: the convex hull, vertices minimal.
void expect_hull(std::span<const Point2> points, std::span<const int> hull) {
  const int m = static_cast<int>(hull.size());
  ASSERT_GE(m, 3);
  for (int i = 0; i < m; ++i) {
    ASSERT_GE(hull[i], 0);
    ASSERT_LT(hull[i], static_cast<int>(points.size()));
    const Point2& a = points[hull[i]];
    const Point2& b = points[hull[(i + 1) % m]];
    const Point2& c = points[hull[(i + 2) % m]];
    ASSERT_GT(turn(a, b, c), 0) << "vertex " << (i + 1) % m << " of " << m;
    for (const Point2& p : points) ASSERT_GE(turn(a, b, p), 0) << "a point right of edge " << i;
  }
}

std::vector<Point2> random_points(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 3 + static_cast<int>(u(rng) * 60);
  const int kind = static_cast<int>(u(rng) * 3);
  std::vector<Point2> p;
  for (int i = 0; i < n; ++i) {
    if (kind == 0) p.push_back({u(rng) * 10 - 5, u(rng) * 10 - 5});
    // Lattice: duplicates, collinear runs (the pixel-corner case).
    if (kind == 1) p.push_back({std::floor(u(rng) * 5) - 0.5, std::floor(u(rng) * 4) - 0.5});
    if (kind == 2) {  // on a circle and its centre, some repeated
      const double a = std::floor(u(rng) * 12) * 0.5235987755982988;
      p.push_back(i % 5 == 0 ? Point2{0, 0} : Point2{std::cos(a), std::sin(a)});
    }
  }
  return p;
}

TEST(ConvexHull2d, IsTheHullInEitherSortOrder) {
  auto rng = testing::test_rng();
  std::vector<int> hull, by_rows;
  int polygons = 0;
  for (int iter = 0; iter < testing::property_cases(2000); ++iter) {
    std::vector<Point2> p = random_points(rng);
    convex_hull_2d(p, hull);
    // Collinear or coincident input: no polygon, every point on the segment between the ends.
    if (hull.size() < 3) {
      for (const Point2& q : p) ASSERT_EQ(turn(p.front(), p.back(), q), 0);
      continue;
    }
    ++polygons;
    expect_hull(p, hull);
    // Sorted by (y, x) instead: the same vertices, counter-clockwise too.
    std::vector<Point2> q = p;
    std::sort(q.begin(), q.end(), [](const Point2& a, const Point2& b) { return a.y < b.y || (a.y == b.y && a.x < b.x); });
    convex_hull_2d_sorted(q, by_rows);
    expect_hull(q, by_rows);
    ASSERT_EQ(by_rows.size(), hull.size());
  }
  EXPECT_GT(polygons, testing::property_cases(2000) / 2);
}

TEST(ConvexHull2d, SmallAndDegenerateInputs) {
  std::vector<int> hull;
  std::vector<Point2> none;
  convex_hull_2d(none, hull);
  EXPECT_TRUE(hull.empty());
  std::vector<Point2> two{{1, 1}, {0, 0}};
  convex_hull_2d(two, hull);
  EXPECT_EQ(hull.size(), 2u);
  std::vector<Point2> line{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {1, 1}};
  convex_hull_2d(line, hull);
  EXPECT_EQ(hull.size(), 2u);
  std::vector<Point2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {1, 1}};
  convex_hull_2d(square, hull);
  EXPECT_EQ(hull.size(), 4u);
  const auto before = testing::allocation_count();
  convex_hull_2d(square, hull);
  EXPECT_EQ(testing::allocation_count(), before);
}

}  // namespace
}  // namespace cellwatch
