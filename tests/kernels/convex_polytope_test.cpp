#include "kernels/convex_polytope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "tests/kernels/allocation_counter.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

TEST(ConvexPolytope, AxisAlignedBoxIsExact) {
  const auto box = ConvexPolytope::box(Aabb::from_min_max({-1, 0, 2}, {3, 0.5, 5}));
  EXPECT_EQ(box.validate(1e-12), "");
  EXPECT_EQ(box.vertices().size(), 8u);
  EXPECT_EQ(box.face_count(), 6);
  EXPECT_DOUBLE_EQ(box.volume(), 4 * 0.5 * 3);
  const Vec3 c = box.centroid();
  EXPECT_NEAR(c.x, 1, 1e-14);
  EXPECT_NEAR(c.y, 0.25, 1e-14);
  EXPECT_NEAR(c.z, 3.5, 1e-14);
  EXPECT_TRUE(box.contains({3, 0.5, 5}));
  EXPECT_FALSE(box.contains({3 + 1e-9, 0.5, 5}));
  EXPECT_TRUE(box.contains({3 + 1e-9, 0.5, 5}, 2e-9));
  EXPECT_NEAR(box.max_plane_distance({0, 0.25, 3.5}), -0.25, 1e-15);
  EXPECT_EQ(box.triangles().size(), 12u);
}

TEST(Aabb, ReachIsTheLargestDistanceOfACornerFromTheCentreAlongTheNormal) {
  // Oracle: the eight corners. The clipper and the known space skip a plane when the box's centre
  // plus this reach stays inside it, so a reach too small would skip planes that cut.
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < testing::property_cases(2000); ++i) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    const Aabb box = Aabb::from_min_max(cwise_min(a, b), cwise_max(a, b));
    Vec3 n{u(rng), u(rng), u(rng)};
    n = (1.0 / norm(n)) * n;
    double largest = -1;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner{c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y, c & 4 ? box.max.z : box.min.z};
      largest = std::max(largest, dot(n, corner - box.center()));
    }
    EXPECT_NEAR(box.reach(n), largest, 1e-12);
  }
}

TEST(ConvexPolytope, EmptyBoxGivesEmptyPolytope) {
  const auto p = ConvexPolytope::box(Aabb{});
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(p.volume(), 0);
  EXPECT_FALSE(p.contains({0, 0, 0}, 1e9));
  EXPECT_EQ(p.validate(0), "");
}

TEST(ConvexPolytope, TransformKeepsVolumeAndMovesPlanes) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(-2, 2), s(0.1, 3);
  for (int i = 0; i < testing::property_cases(500); ++i) {
    const Vec3 size{s(rng), s(rng), s(rng)};
    const Pose X = Pose::from_rpy({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
    const auto box = ConvexPolytope::box(X, size);
    ASSERT_EQ(box.validate(1e-12), "");
    EXPECT_NEAR(box.volume(), size.x * size.y * size.z, 1e-12);
    // A point given in box coordinates is inside exactly when its coordinates are within half-size.
    const Vec3 local{u(rng) * size.x / 3, u(rng) * size.y / 3, u(rng) * size.z / 3};
    const bool inside = std::abs(local.x) <= size.x / 2 && std::abs(local.y) <= size.y / 2 &&
                        std::abs(local.z) <= size.z / 2;
    EXPECT_EQ(box.contains(X * local, 0), inside);
    const Vec3 c = box.centroid();
    EXPECT_NEAR(norm(c - X.t), 0, 1e-12);
    for (const Vec3& v : box.vertices()) EXPECT_TRUE(box.bounds().contains(v));
  }
}

TEST(ConvexPolytope, NewellPlanesOfATetrahedron) {
  ConvexPolytope t;
  for (const Vec3& v : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) t.add_vertex(v);
  t.add_face({0, 2, 1});
  t.add_face({0, 1, 3});
  t.add_face({0, 3, 2});
  t.add_face({1, 2, 3});
  EXPECT_EQ(t.validate(1e-12), "");
  EXPECT_NEAR(t.volume(), 1.0 / 6, 1e-15);
  EXPECT_NEAR(t.plane(3).normal.x, 1 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(t.plane(3).offset, 1 / std::sqrt(3.0), 1e-15);
  const Vec3 c = t.centroid();
  EXPECT_NEAR(c.x, 0.25, 1e-15);
}

TEST(ConvexPolytope, ValidateReportsBrokenPolytopes) {
  auto box = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  ConvexPolytope missing_face;
  for (const Vec3& v : box.vertices()) missing_face.add_vertex(v);
  for (int f = 0; f < 5; ++f) missing_face.add_face(box.face(f), box.plane(f));
  EXPECT_NE(missing_face.validate(1e-12).find("no twin"), std::string::npos);
  ConvexPolytope outside = box;
  outside.add_vertex({2, 2, 2});
  EXPECT_NE(outside.validate(1e-12).find("outside face"), std::string::npos);
}

// A prism over a regular n-gon: 2n vertices, n + 2 faces.
ConvexPolytope prism(int n) {
  ConvexPolytope p;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      p.add_vertex({std::cos(a), std::sin(a), static_cast<double>(z)});
    }
  std::vector<int> f;
  for (int i = n - 1; i >= 0; --i) f.push_back(i);
  p.add_face(f);
  f.clear();
  for (int i = 0; i < n; ++i) f.push_back(n + i);
  p.add_face(f);
  for (int i = 0; i < n; ++i) p.add_face({i, (i + 1) % n, n + (i + 1) % n, n + i});
  return p;
}

// A reused slot (ReusableList<FusedObject>) receives polytopes of ever new largest sizes: with
// headroom its buffers grow geometrically, not once per new size (what left about 2 allocations
// per cycle at 640x480), and a size it has held before costs nothing.
TEST(ConvexPolytope, CopyAssignmentGrowsWithHeadroom) {
  std::vector<ConvexPolytope> sources;
  for (int n = 3; n <= 200; ++n) sources.push_back(prism(n));
  ASSERT_EQ(sources.back().validate(1e-9), "");
  ConvexPolytope slot;
  const auto before = testing::allocation_count();
  for (const ConvexPolytope& s : sources) slot = s;
  const auto growing = testing::allocation_count() - before;
  EXPECT_EQ(slot.vertices().size(), 400u);
  EXPECT_EQ(slot.validate(1e-9), "");
  EXPECT_LE(growing, 4u * 10u);  // 4 buffers, log_1.5(400 / 16) + 1 steps
  const auto again = testing::allocation_count();
  for (const ConvexPolytope& s : sources) slot = s;
  EXPECT_EQ(testing::allocation_count(), again);
}

}  // namespace
}  // namespace cellwatch
