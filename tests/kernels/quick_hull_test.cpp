#include "kernels/quick_hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "kernels/exact_predicates.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/hull_checks.h"
#include "tests/kernels/polytope_oracles.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::Rng;
using testing::uniform;

// Largest relative volume excess over qhull's hull seen by the oracle comparisons of one test.
struct Excess {
  double worst = 0;
  int cases = 0;
  ~Excess() {
    if (cases) std::printf("[ own hull ] %d hulls, volume at most %.3g relative above qhull's\n", cases, worst);
  }
};

// The own hull against qhull as the oracle (testing::expect_is_the_hull), never smaller than
// qhull's hull and not larger beyond round-off.
void compare_with_qhull(QuickHull& quick, std::span<const Vec3> points, Excess& excess, bool same_vertex_count = true) {
  ConvexPolytope hull;
  ASSERT_EQ(quick.build(points, hull), HullStatus::ok);
  const testing::QhullHull oracle = testing::expect_is_the_hull(hull, points);
  excess.worst = std::max(excess.worst, hull.volume() / oracle.volume - 1);
  ++excess.cases;
  if (same_vertex_count) {
    EXPECT_EQ(static_cast<int>(hull.vertices().size()), oracle.vertex_count);
  }
}

TEST(ExactPredicates, OrientationIsExactWhereRoundingLies) {
  // Exactly representable coplanar points, near the origin and far from it (where the naive
  // determinant is mostly round-off), and points a hair off their plane.
  EXPECT_EQ(orientation({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 5, 0}), 0);
  EXPECT_EQ(orientation({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 5, 1e-300}), 1);
  EXPECT_EQ(orientation({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 5, -1e-300}), -1);
  const Vec3 big{1e8, 1e8, 1e8};
  EXPECT_EQ(orientation(big, big + Vec3{1, 0, 0}, big + Vec3{0, 1, 0}, big + Vec3{0.5, 0.5, 0}), 0);
  EXPECT_EQ(orientation(big, big + Vec3{1, 0, 0}, big + Vec3{0, 1, 0}, big + Vec3{0.5, 0.5, 1.4901161193847656e-8}), 1);
  // Against a sign computed by hand in exact arithmetic: nearly collinear base, tiny height.
  const double e = std::ldexp(1.0, -60);
  EXPECT_EQ(orientation({0, 0, 0}, {1, e, 0}, {2, 2 * e, e}, {0, 0, 1}), 0);  // (1,e,0) x (2,2e,e) = (e^2, -e, 0)
  EXPECT_EQ(orientation({0, 0, 0}, {1, e, 0}, {2, 2 * e, e}, {1, 0, 0}), 1);   // dot with (1, 0, 0) = e^2 > 0
  EXPECT_EQ(orientation({0, 0, 0}, {1, e, 0}, {2, 2 * e, e}, {-1, 0, 0}), -1);
}

TEST(ExactPredicates, AccurateCrossOfASliver) {
  const double e = std::ldexp(1.0, -40);
  const Vec3 o{3.0, 3.0, 3.0};
  const Vec3 n = accurate_cross(o, o + Vec3{1, 0, 0}, o + Vec3{2, e, 0});
  EXPECT_EQ(n.x, 0);
  EXPECT_EQ(n.y, 0);
  EXPECT_EQ(n.z, e);
}

TEST(QuickHull, BoxCornersGiveSixQuads) {
  const auto box = ConvexPolytope::box(Aabb::from_min_max({-1, 0, 2}, {3, 0.5, 5}));
  std::vector<Vec3> pts(box.vertices().begin(), box.vertices().end());
  QuickHull quick;
  ConvexPolytope hull;
  ASSERT_EQ(quick.build(pts, hull), HullStatus::ok);
  EXPECT_EQ(hull.validate(1e-12), "");
  EXPECT_EQ(hull.vertices().size(), 8u);
  EXPECT_EQ(hull.face_count(), 6);
  for (int f = 0; f < hull.face_count(); ++f) EXPECT_EQ(hull.face(f).size(), 4u);
  EXPECT_NEAR(hull.volume(), 6.0, 1e-13);
}

TEST(QuickHull, PointsOnFacesEdgesAndInsideOfABoxAreNotVertices) {
  auto rng = testing::test_rng();
  QuickHull quick;
  Excess excess;
  for (int i = 0; i < testing::property_cases(300); ++i) {
    const Aabb b = Aabb::from_min_max({0, 0, 0}, {2, 1, 1.5});
    const ConvexPolytope corners = ConvexPolytope::box(b);
    std::vector<Vec3> pts;
    for (int k = 0; k < 200; ++k) {
      Vec3 p = testing::uniform_in_box(rng, b);
      const int axis = k % 3;
      if (k % 2 == 0) p[axis] = (k % 4 == 0) ? b.min[axis] : b.max[axis];  // on a face
      if (k % 6 == 0) p[(axis + 1) % 3] = b.max[(axis + 1) % 3];          // on an edge
      pts.push_back(p);
    }
    pts.insert(pts.end(), corners.vertices().begin(), corners.vertices().end());
    std::shuffle(pts.begin(), pts.end(), rng);
    ConvexPolytope hull;
    ASSERT_EQ(quick.build(pts, hull), HullStatus::ok);
    ASSERT_EQ(hull.validate(1e-12), "");
    EXPECT_EQ(hull.face_count(), 6);
    EXPECT_EQ(hull.vertices().size(), 8u);
    EXPECT_NEAR(hull.volume(), 3.0, 1e-12);
    compare_with_qhull(quick, pts, excess);
    if (::testing::Test::HasFailure()) break;
  }
}

// The oracle comparison over `cases` (scaled by testing::property_cases) point sets
// `make(rng, i)`; an empty set skips the case. Stops at the first failing case.
template <typename Make>
void compare_cases(int cases, bool same_vertex_count, Make&& make) {
  auto rng = testing::test_rng();
  QuickHull quick;
  Excess excess;
  for (int i = 0; i < testing::property_cases(cases); ++i) {
    const std::vector<Vec3> pts = make(rng, i);
    if (pts.empty()) continue;
    compare_with_qhull(quick, pts, excess, same_vertex_count);
    if (::testing::Test::HasFailure()) break;
  }
}

// The oracle comparison over random clouds `cloud(rng, n, centre)` of min_points..400 points
// centred in a 10 m cube.
template <typename Cloud>
void compare_random_clouds(int min_points, Cloud&& cloud, bool same_vertex_count) {
  compare_cases(1000, same_vertex_count, [&](Rng& rng, int) {
    const int n = static_cast<int>(uniform(rng, min_points, 400));
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {10, 10, 10}));
    return cloud(rng, n, c);
  });
}

TEST(QuickHull, RandomSphereLikeCloudsMatchQhull) {
  compare_random_clouds(4, [](Rng& rng, int n, const Vec3& c) { return testing::sphere_cloud(rng, n, c, uniform(rng, 0.01, 2)); },
                        true);
}

TEST(QuickHull, RandomCubeLikeCloudsWithDuplicatesMatchQhull) {
  compare_random_clouds(4, [](Rng& rng, int n, const Vec3& c) {
    auto pts = testing::cube_cloud(rng, n, c, uniform(rng, 0.01, 2));
    for (int k = 0; k < n / 4; ++k) pts.push_back(pts[static_cast<size_t>(uniform(rng, 0, n - 1))]);
    return pts;
  }, true);
}

TEST(QuickHull, RandomFlatishCloudsMatchQhull) {
  // qhull merges nearly coplanar facets of such slabs by its own precision rules: the vertex
  // counts may differ, the volumes may not.
  compare_random_clouds(8, [](Rng& rng, int n, const Vec3& c) {
    return testing::flat_cloud(rng, n, c, uniform(rng, 0.1, 2), std::pow(10.0, uniform(rng, -4, -1)));
  }, false);
}

// Lattice points: exact coplanarity and collinearity everywhere, the hardest case for a hull
// that decides by rounded distances.
TEST(QuickHull, RandomLatticeCloudsMatchQhull) {
  QuickHull probe_hull;
  compare_cases(1000, false, [&](Rng& rng, int i) {
    const int n = static_cast<int>(uniform(rng, 8, 300));
    const int side = static_cast<int>(uniform(rng, 2, 9));
    const double step = i % 2 ? 0.25 : 0.1;  // binary-exact steps and inexact ones
    const Vec3 o = testing::uniform_in_box(rng, Aabb::from_center_size({}, {10, 10, 10}));
    std::vector<Vec3> pts;
    for (int k = 0; k < n; ++k) {
      const auto g = [&] { return step * static_cast<int>(uniform(rng, 0, side + 1)); };
      pts.push_back(i % 4 < 2 ? Vec3{g(), g(), g()} : o + Vec3{g(), g(), g()});
    }
    Aabb b;
    for (const Vec3& p : pts) b.extend(p);
    if (b.size().x < 1e-9 || b.size().y < 1e-9 || b.size().z < 1e-9) return std::vector<Vec3>{};
    ConvexPolytope probe;
    if (probe_hull.build(pts, probe) == HullStatus::thickened) return std::vector<Vec3>{};  // all in one lattice plane
    return pts;
  });
}

// Shadow-hull-like input: rows of points on a tilted wall (collinear per row, coplanar overall),
// their projections onto a far plane, and some points on the far plane's outline edges.
TEST(QuickHull, RowsOnPlanesMatchQhull) {
  compare_cases(500, false, [](Rng& rng, int i) {
    const Mat3 R = testing::random_rotation(rng);
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {6, 6, 6}));
    const int rows = static_cast<int>(uniform(rng, 1, 12)), cols = static_cast<int>(uniform(rng, 2, 12));
    const double depth = uniform(rng, 0.5, 3), far = depth + uniform(rng, 0.1, 3);
    const double tilt = i % 3 == 0 ? 0 : uniform(rng, -0.5, 0.5);
    std::vector<Vec3> pts;
    for (int r = 0; r <= rows; ++r)
      for (int k = 0; k <= cols; ++k) {
        const double x = 0.01 * k - 0.005 * cols, y = 0.01 * r - 0.005 * rows;
        const double z = depth + tilt * x;
        pts.push_back(c + R * Vec3{x * z, y * z, z});
        if (r == 0 || k == 0 || r == rows || k == cols) pts.push_back(c + R * Vec3{x * far, y * far, far});
      }
    if (rows == 1 && cols <= 2) pts.push_back(c + R * Vec3{0, 0, far + 0.1});
    return pts;
  });
}

// Long thin needles far from the origin: most of their triangles are slivers, whose rounded cross
// product QuickHull must not trust (it falls back to accurate_cross), beside well-shaped ones (the
// rounded normal with its wider margin). Every point must satisfy every plane in floating point.
TEST(QuickHull, NeedleCloudsOfSliversMatchQhull) {
  compare_cases(500, false, [](Rng& rng, int i) {
    const Mat3 R = testing::random_rotation(rng);
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {20, 20, 20}));
    const double length = uniform(rng, 0.5, 5), radius = std::pow(10.0, uniform(rng, -5, -2));
    const int n = static_cast<int>(uniform(rng, 8, 300));
    std::vector<Vec3> pts;
    for (int k = 0; k < n; ++k) {
      const double a = uniform(rng, 0, 6.283185307179586), x = i % 2 ? uniform(rng, 0, length) : length * (k % 7) / 6;
      pts.push_back(c + R * Vec3{x, radius * std::cos(a), radius * std::sin(a)});
    }
    return pts;
  });
}

TEST(QuickHull, DegenerateAndInvalidInputAsConvexHull) {
  auto rng = testing::test_rng();
  QuickHull quick;
  for (int i = 0; i < testing::property_cases(300); ++i) {
    const int rank = i % 3;
    const Mat3 R = testing::random_rotation(rng);
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {20, 20, 20}));
    std::vector<Vec3> pts(static_cast<size_t>(uniform(rng, 1, 100)));
    for (Vec3& p : pts) {
      Vec3 local{uniform(rng, -1e-8, 1e-8), uniform(rng, -1e-8, 1e-8), uniform(rng, -1e-8, 1e-8)};
      for (int k = 0; k < rank; ++k) local[k] = uniform(rng, -1, 1);
      p = c + R * local;
    }
    ConvexPolytope a, b;
    ASSERT_EQ(quick.build(pts, a), HullStatus::thickened);
    ASSERT_EQ(convex_hull(pts, b), HullStatus::thickened);
    EXPECT_EQ(a.vertices().size(), b.vertices().size());
    EXPECT_DOUBLE_EQ(a.volume(), b.volume());
    testing::expect_contains_all(a, pts);
  }
  ConvexPolytope out;
  EXPECT_EQ(quick.build({}, out), HullStatus::empty_input);
  const std::vector<Vec3> bad{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::numeric_limits<double>::quiet_NaN()}};
  EXPECT_EQ(quick.build(bad, out), HullStatus::invalid_input);
  EXPECT_TRUE(out.empty());
}

TEST(QuickHull, LargestCoordinatesStillWork) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.push_back({kMaxCoordinate * (i & 1), kMaxCoordinate * ((i >> 1) & 1), -kMaxCoordinate * ((i >> 2) & 1)});
  pts.push_back({0.5 * kMaxCoordinate, 0.5 * kMaxCoordinate, -0.5 * kMaxCoordinate});
  QuickHull quick;
  ConvexPolytope hull;
  ASSERT_EQ(quick.build(pts, hull), HullStatus::ok);
  EXPECT_EQ(hull.validate(1e-12 * kMaxCoordinate), "");
  EXPECT_NEAR(hull.volume(), 1e27, 1e15);
  testing::expect_contains_all(hull, pts);
}

TEST(QuickHull, NoAllocationAfterWarmUp) {
  auto rng = testing::test_rng();
  std::vector<std::vector<Vec3>> clouds;
  for (int i = 0; i < 20; ++i) {
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {10, 10, 10}));
    clouds.push_back(i % 2 ? testing::sphere_cloud(rng, 300, c, 1.0) : testing::cube_cloud(rng, 300, c, 1.0));
  }
  QuickHull quick;
  ConvexPolytope hull;
  for (const auto& cloud : clouds) ASSERT_EQ(quick.build(cloud, hull), HullStatus::ok);  // warm-up
  const auto before = testing::allocation_count();
  for (int round = 0; round < 3; ++round)
    for (const auto& cloud : clouds) ASSERT_EQ(quick.build(cloud, hull), HullStatus::ok);
  EXPECT_EQ(testing::allocation_count(), before);
}

}  // namespace
}  // namespace cellwatch
