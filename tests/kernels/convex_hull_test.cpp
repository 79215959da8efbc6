#include "kernels/convex_hull.h"

#include <gtest/gtest.h>

#include <limits>

#include "tests/kernels/hull_checks.h"
#include "tests/kernels/polytope_oracles.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::Rng;
using testing::uniform;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using testing::expect_contains_all;
using testing::expect_faces_ccw;
using testing::expect_vertices_are_inputs;
using testing::scale_of;

// The full set of properties of a non-degenerate hull, against qhull's own hull as the oracle.
void check_hull(std::span<const Vec3> points) {
  ConvexPolytope hull;
  ASSERT_EQ(convex_hull(points, hull), HullStatus::ok);
  const double scale = scale_of(points);
  EXPECT_EQ(hull.validate(1e-12 * scale), "");
  expect_contains_all(hull, points);
  expect_vertices_are_inputs(hull, points);
  expect_faces_ccw(hull);
  const testing::QhullHull oracle = testing::qhull_hull(points);
  EXPECT_NEAR(hull.volume(), oracle.volume, 1e-9 * oracle.volume + 1e-15 * scale * scale * scale);
  EXPECT_EQ(static_cast<int>(hull.vertices().size()), oracle.vertex_count);
}

TEST(ConvexHull, BoxCornersGiveSixQuads) {
  const auto box = ConvexPolytope::box(Aabb::from_min_max({-1, 0, 2}, {3, 0.5, 5}));
  std::vector<Vec3> pts(box.vertices().begin(), box.vertices().end());
  ConvexPolytope hull;
  ASSERT_EQ(convex_hull(pts, hull), HullStatus::ok);
  EXPECT_EQ(hull.validate(1e-12), "");
  EXPECT_EQ(hull.vertices().size(), 8u);
  EXPECT_EQ(hull.face_count(), 6);
  for (int f = 0; f < 6; ++f) EXPECT_EQ(hull.face(f).size(), 4u);
  EXPECT_NEAR(hull.volume(), 6.0, 1e-13);
  expect_faces_ccw(hull);
  // Each plane is one of the box's planes.
  for (const Plane& pl : hull.planes()) {
    bool found = false;
    for (const Plane& q : box.planes()) found |= norm(pl.normal - q.normal) < 1e-14 && std::fabs(pl.offset - q.offset) < 1e-13;
    EXPECT_TRUE(found);
  }
}

TEST(ConvexHull, PointsOnFacesAndInsideOfABoxAreNotVertices) {
  auto rng = testing::test_rng();
  const Aabb b = Aabb::from_min_max({0, 0, 0}, {2, 1, 1});
  const ConvexPolytope corners = ConvexPolytope::box(b);
  std::vector<Vec3> pts(corners.vertices().begin(), corners.vertices().end());
  for (int i = 0; i < 500; ++i) {
    Vec3 p = testing::uniform_in_box(rng, b);
    if (i % 2 == 0) p[i % 3] = (i % 4 == 0) ? b.min[i % 3] : b.max[i % 3];  // on a face
    pts.push_back(p);
  }
  pts.push_back(pts[0]);  // a duplicate corner
  ConvexPolytope hull;
  ASSERT_EQ(convex_hull(pts, hull), HullStatus::ok);
  EXPECT_EQ(hull.validate(1e-12), "");
  EXPECT_EQ(hull.face_count(), 6);
  EXPECT_EQ(hull.vertices().size(), 8u);
  EXPECT_NEAR(hull.volume(), 2.0, 1e-12);
  expect_contains_all(hull, pts);
}

TEST(ConvexHull, Tetrahedron) {
  const std::vector<Vec3> pts{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.1, 0.1}};
  ConvexPolytope hull;
  ASSERT_EQ(convex_hull(pts, hull), HullStatus::ok);
  EXPECT_EQ(hull.face_count(), 4);
  EXPECT_EQ(hull.vertices().size(), 4u);
  EXPECT_NEAR(hull.volume(), 1.0 / 6, 1e-15);
  expect_faces_ccw(hull);
}

TEST(ConvexHull, RandomSphereLikeCloudsMatchQhull) {
  auto rng = testing::test_rng();
  for (int i = 0; i < testing::property_cases(1000); ++i) {
    const int n = static_cast<int>(uniform(rng, 4, 400));
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {10, 10, 10}));
    check_hull(testing::sphere_cloud(rng, n, c, uniform(rng, 0.01, 2)));
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(ConvexHull, RandomCubeLikeCloudsWithDuplicatesMatchQhull) {
  auto rng = testing::test_rng();
  for (int i = 0; i < testing::property_cases(1000); ++i) {
    const int n = static_cast<int>(uniform(rng, 4, 400));
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {10, 10, 10}));
    auto pts = testing::cube_cloud(rng, n, c, uniform(rng, 0.01, 2));
    for (int k = 0; k < n / 4; ++k) pts.push_back(pts[static_cast<size_t>(uniform(rng, 0, n - 1))]);
    check_hull(pts);
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(ConvexHull, RandomFlatishCloudsMatchQhull) {
  auto rng = testing::test_rng();
  for (int i = 0; i < testing::property_cases(1000); ++i) {
    const int n = static_cast<int>(uniform(rng, 8, 400));
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {10, 10, 10}));
    // Relative thickness 1e-4 .. 1e-1 of a radius of at least 0.1 m: always above the thickening
    // threshold, so qhull must resolve it.
    const double rel = std::pow(10.0, uniform(rng, -4, -1));
    check_hull(testing::flat_cloud(rng, n, c, uniform(rng, 0.1, 2), rel));
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(ConvexHull, ReusesCapacity) {
  auto rng = testing::test_rng();
  ConvexPolytope hull;
  ASSERT_EQ(convex_hull(testing::sphere_cloud(rng, 300, {}, 1), hull), HullStatus::ok);
  const Vec3* data = hull.vertices().data();
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(convex_hull(testing::sphere_cloud(rng, 100, {}, 1), hull), HullStatus::ok);
    EXPECT_EQ(hull.vertices().data(), data);
  }
}

// --- degenerate inputs ---

TEST(ConvexHull, EmptyInput) {
  ConvexPolytope hull = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  EXPECT_EQ(convex_hull({}, hull), HullStatus::empty_input);
  EXPECT_TRUE(hull.empty());
  EXPECT_EQ(hull.face_count(), 0);
}

TEST(ConvexHull, NonFiniteOrHugeInput) {
  for (double bad : {kNaN, kInf, -kInf, 1.01 * kMaxCoordinate, -1e200}) {
    std::vector<Vec3> pts{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    pts[2].y = bad;
    ConvexPolytope hull = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
    EXPECT_EQ(convex_hull(pts, hull), HullStatus::invalid_input);
    EXPECT_TRUE(hull.empty());
  }
}

// A thickened result: valid, holds every point, and stays within `thickness` (per missing axis) of
// where the points are.
void check_thickened(std::span<const Vec3> pts, double thickness, double expected_volume, double volume_tol) {
  ConvexPolytope hull;
  ::testing::internal::CaptureStderr();
  const HullStatus s = convex_hull(pts, hull, HullOptions{thickness});
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  ASSERT_EQ(s, HullStatus::thickened);
  const double scale = scale_of(pts);
  EXPECT_EQ(hull.validate(1e-12 * scale), "");
  expect_contains_all(hull, pts);
  expect_faces_ccw(hull);
  EXPECT_NEAR(hull.volume(), expected_volume, volume_tol);
}

TEST(ConvexHull, SinglePointAndDuplicatesGiveACube) {
  const double t = 1e-6;
  check_thickened(std::vector<Vec3>{{1, 2, 3}}, t, 8 * t * t * t, 1e-24);
  check_thickened(std::vector<Vec3>(50, Vec3{-4, 0.5, 7}), t, 8 * t * t * t, 1e-24);
  check_thickened(std::vector<Vec3>{{1, 2, 3}, {1, 2, 3 + 1e-8}}, t, 8 * t * t * (t + 0.5e-8), 1e-24);
}

TEST(ConvexHull, CollinearPointsGiveAThinBox) {
  const double t = 1e-6;
  const Vec3 a{0.3, -1, 2}, d = normalized(Vec3{1, 2, -0.5});
  std::vector<Vec3> pts;
  for (int i = 0; i <= 20; ++i) pts.push_back(a + (0.1 * i) * d);
  // volume() itself loses ~eps (length / t)^2 relative on such needles.
  check_thickened(std::vector<Vec3>{pts.front(), pts.back()}, t, 2.0 * 4 * t * t, 1e-5 * 8 * t * t);
  check_thickened(pts, t, 2.0 * 4 * t * t, 1e-5 * 8 * t * t);
}

TEST(ConvexHull, CoplanarPointsGiveAThinPrism) {
  const double t = 1e-6;
  // Unit square in a tilted plane, with points inside and on its edges.
  const Mat3 R = Mat3::from_rpy(0.3, -0.7, 1.1);
  std::vector<Vec3> pts;
  const Vec3 o{5, -2, 1};
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) pts.push_back(o + R * Vec3{0.1 * i, 0.1 * j, 0});
  }
  check_thickened(pts, t, 1.0 * 2 * t, 1e-6 * 2 * t);
  check_thickened(std::vector<Vec3>{pts[0], pts[10], pts[120]}, t, 0.5 * 2 * t, 1e-6 * t);
}

TEST(ConvexHull, RandomDegenerateCloudsAreThickenedConservatively) {
  auto rng = testing::test_rng();
  for (int i = 0; i < testing::property_cases(1000); ++i) {
    const int rank = i % 3;
    const double t = std::pow(10.0, uniform(rng, -7, -4));
    const Mat3 R = testing::random_rotation(rng);
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {20, 20, 20}));
    const double size = uniform(rng, 0.01, 3);
    const int n = static_cast<int>(uniform(rng, 1, 300));
    std::vector<Vec3> pts(n);
    for (Vec3& p : pts) {
      // Spread along the first `rank` local axes, jitter well below the thickness elsewhere.
      Vec3 local{uniform(rng, -0.05, 0.05) * t, uniform(rng, -0.05, 0.05) * t, uniform(rng, -0.05, 0.05) * t};
      for (int k = 0; k < rank; ++k) local[k] = uniform(rng, -size, size);
      p = c + R * local;
    }
    ConvexPolytope hull;
    const HullStatus s = convex_hull(pts, hull, HullOptions{t});
    ASSERT_EQ(s, HullStatus::thickened) << "rank " << rank << " n " << n;
    ASSERT_EQ(hull.validate(1e-12 * scale_of(pts)), "");
    expect_contains_all(hull, pts);
    // Not much larger than needed: every vertex within 2 t (per axis) of the points' bounding box
    // in the local frame.
    Aabb local_box;
    for (const Vec3& p : pts) local_box.extend(R.transposed() * (p - c));
    for (const Vec3& v : hull.vertices()) EXPECT_TRUE(local_box.inflated(2 * t + 1e-12).contains(R.transposed() * (v - c)));
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(ConvexHull, NearlyFlatAboveThicknessIsNeverAFailure) {
  auto rng = testing::test_rng();
  for (int i = 0; i < testing::property_cases(300); ++i) {
    const double t = 1e-6;
    const auto pts = testing::flat_cloud(rng, static_cast<int>(uniform(rng, 4, 200)),
                                         testing::uniform_in_box(rng, Aabb::from_center_size({}, {100, 100, 100})),
                                         uniform(rng, 0.01, 1), uniform(rng, 1, 30) * t);
    ConvexPolytope hull;
    ::testing::internal::CaptureStderr();
    const HullStatus s = convex_hull(pts, hull, HullOptions{t});
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    ASSERT_TRUE(s == HullStatus::ok || s == HullStatus::thickened) << to_string(s);
    EXPECT_EQ(hull.validate(1e-9), "");
    expect_contains_all(hull, pts);
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(ConvexHull, LargestCoordinatesStillWork) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.push_back({kMaxCoordinate * (i & 1), kMaxCoordinate * ((i >> 1) & 1), -kMaxCoordinate * ((i >> 2) & 1)});
  ConvexPolytope hull;
  ASSERT_EQ(convex_hull(pts, hull), HullStatus::ok);
  EXPECT_EQ(hull.validate(1e-12 * kMaxCoordinate), "");
  EXPECT_NEAR(hull.volume(), 1e27, 1e15);
  expect_contains_all(hull, pts);
}

TEST(ConvexHull, QhullErrorsAreCaughtQuietly) {
  // Exactly coplanar points with no thickening reach qhull, which raises "initial simplex is
  // flat": caught, nothing on stderr, and the nearly-flat fallback gives the prism.
  std::vector<Vec3> pts;
  const Mat3 R = Mat3::from_rpy(0.2, 0.4, -0.3);
  for (int i = 0; i < 30; ++i) pts.push_back(R * Vec3{std::cos(0.3 * i), std::sin(0.7 * i), 0});
  for (Vec3& p : pts) p = R.transposed() * p;  // back to exactly z = 0
  ConvexPolytope hull;
  ::testing::internal::CaptureStderr();
  const HullStatus s = convex_hull(pts, hull, HullOptions{0});
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  ASSERT_EQ(s, HullStatus::thickened);
  expect_contains_all(hull, pts);
  for (const Vec3& v : hull.vertices()) EXPECT_LE(std::fabs(v.z), 1e-12);
}

TEST(ConvexHull, StatusNames) {
  EXPECT_STREQ(to_string(HullStatus::ok), "ok");
  EXPECT_STREQ(to_string(HullStatus::thickened), "thickened");
  EXPECT_STREQ(to_string(HullStatus::empty_input), "empty_input");
  EXPECT_STREQ(to_string(HullStatus::invalid_input), "invalid_input");
  EXPECT_STREQ(to_string(HullStatus::failed), "failed");
}

}  // namespace
}  // namespace cellwatch
