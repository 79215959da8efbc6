#include "engine/known_space.h"

#include <gtest/gtest.h>

#include <vector>

#include "kernels/pose.h"
#include "tests/engine/scene_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

// A box of random size and orientation, centred within `spread` of the origin.
ConvexPolytope rotated_box(std::mt19937_64& rng, double spread, double lo_size, double hi_size) {
  std::uniform_real_distribution<double> c(-spread, spread), s(lo_size, hi_size), a(-3.2, 3.2);
  const Vec3 half{s(rng) / 2, s(rng) / 2, s(rng) / 2};
  ConvexPolytope p = ConvexPolytope::box(Aabb::from_min_max(-1.0 * half, half));
  p.transform(Pose::from_rpy({c(rng), c(rng), c(rng)}, {a(rng), a(rng), a(rng)}));
  return p;
}

TEST(KnownSpace, ExplainedAndUnexplainedAgreeWithThePointOracle) {
  // Oracle: explains(point), the definition K ∩ N point by point. A polytope explained as a whole
  // holds no point the oracle leaves unexplained; every unexplained point of a polytope lies in one
  // of the pieces unexplained() returns (the convex differences behind both).
  auto rng = testing::test_rng();
  int explained = 0, partly = 0;
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    const int n = 3;
    std::vector<std::vector<ShadowHull>> virt(n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) {
        ShadowHull h;
        h.polytope = rotated_box(rng, 0.8, 0.8, 2.5);
        h.sensor = i;
        h.segment = k;
        h.link = k;
        virt[i].push_back(h);
      }
    std::vector<ConvexPolytope> bodies;
    for (int b = 0; b < 2; ++b) bodies.push_back(rotated_box(rng, 0.8, 1.5, 3.5));
    std::vector<std::span<const ShadowHull>> views(virt.begin(), virt.end());
    KnownSpace known;
    known.set(views, bodies);
    const ConvexPolytope p = rotated_box(rng, 0.6, 0.1, 1.0);
    const bool whole = known.explains(p);
    ReusableList<ConvexPolytope> rest;
    known.unexplained(p, rest);
    explained += whole;
    partly += !whole && !rest.empty();
    for (int k = 0; k < 200; ++k) {
      const Vec3 x = testing::random_point_in(rng, p, 3);  // near vertices and faces too
      if (known.explains(x)) continue;
      EXPECT_FALSE(whole) << "iteration " << iter << ": an explained polytope holds an unexplained point";
      bool in_rest = false;
      for (const ConvexPolytope& piece : rest) in_rest = in_rest || piece.contains(x, 1e-6);
      ASSERT_TRUE(in_rest) << "iteration " << iter << ": an unexplained point is in no piece";
    }
  }
  EXPECT_GT(explained, 0);
  EXPECT_GT(partly, 0);
}

TEST(KnownSpace, SensorsKnownToHoldThePolytopeGiveTheSameAnswers) {
  // Fusion passes, per sensor, whether the tuple's member there is a known hull (which lies in one
  // of that sensor's virtual hulls); the sensor's test is then skipped. Oracle: the same query
  // without the flags, and the point-by-point definition for the pieces.
  auto rng = testing::test_rng();
  int skipped = 0, explained = 0;
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    const int n = 3;
    const ConvexPolytope p = rotated_box(rng, 0.6, 0.1, 1.0);
    std::vector<std::vector<ShadowHull>> virt(n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) {
        ShadowHull h;
        // Some sensors get a member around p, as a known member's virtual hull would be.
        h.polytope = k == 0 && rng() % 2 ? ConvexPolytope::box(p.bounds().inflated(0.05)) : rotated_box(rng, 0.8, 0.8, 2.5);
        h.sensor = i;
        h.segment = h.link = k;
        virt[i].push_back(h);
      }
    std::vector<ConvexPolytope> bodies;
    for (int b = 0; b < 2; ++b) bodies.push_back(rotated_box(rng, 0.8, 1.5, 3.5));
    std::vector<std::span<const ShadowHull>> views(virt.begin(), virt.end());
    std::vector<unsigned char> inside(n, 0);
    for (int i = 0; i < n; ++i)
      for (const ShadowHull& h : virt[i]) {
        bool all = true;
        for (const Vec3& v : p.vertices()) all = all && h.polytope.contains(v, 0);
        inside[i] = inside[i] || all;
      }
    for (const unsigned char f : inside) skipped += f;
    KnownSpace known;
    known.set(views, bodies);
    const bool whole = known.explains(p);
    EXPECT_EQ(known.explains(p, inside), whole) << "iteration " << iter;
    explained += whole;
    ReusableList<ConvexPolytope> rest;
    known.unexplained(p, rest, inside);
    for (int k = 0; k < 200; ++k) {
      const Vec3 x = testing::random_point_in(rng, p, 3);
      if (known.explains(x)) continue;
      bool in_rest = false;
      for (const ConvexPolytope& piece : rest) in_rest = in_rest || piece.contains(x, 1e-6);
      ASSERT_TRUE(in_rest) << "iteration " << iter << ": an unexplained point is in no piece";
    }
  }
  EXPECT_GT(skipped, 0);
  EXPECT_GT(explained, 0);
}

TEST(KnownSpace, BodiesHoldABoxExactlyWhenOnePosedBodyHoldsEveryCorner) {
  // Fusion drops an all-known partial tuple unintersected when a grown body box holds its boxes'
  // overlap. The bodies are posed boxes: their bounds are not them. Oracle: the box's 8 corners
  // against each body polytope; boxes inside a body's bounds but not inside the body must fail.
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(-1.5, 1.5), size(0.02, 1.2);
  int held = 0, only_in_bounds = 0;
  for (int iter = 0; iter < testing::property_cases(200); ++iter) {
    std::vector<ConvexPolytope> bodies;
    for (int b = 0; b < 2; ++b) bodies.push_back(rotated_box(rng, 0.8, 1.0, 3.0));
    KnownSpace known;
    known.set({}, bodies);
    for (int k = 0; k < 50; ++k) {
      const Vec3 lo{u(rng), u(rng), u(rng)};
      const Aabb box = Aabb::from_min_max(lo, lo + Vec3{size(rng), size(rng), size(rng)});
      bool oracle = false, in_bounds = false;
      for (const ConvexPolytope& b : bodies) {
        bool all = true, all_bounds = true;
        for (int c = 0; c < 8; ++c) {
          const Vec3 v{c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y, c & 4 ? box.max.z : box.min.z};
          all = all && b.contains(v, 0);
          all_bounds = all_bounds && b.bounds().contains(v);
        }
        oracle = oracle || all;
        in_bounds = in_bounds || all_bounds;
      }
      ASSERT_EQ(known.bodies_hold(box), oracle) << "iteration " << iter << " box " << k;
      held += oracle;
      only_in_bounds += in_bounds && !oracle;
    }
  }
  EXPECT_GT(held, 0);
  EXPECT_GT(only_in_bounds, 0);
  KnownSpace everywhere;  // no bodies: N is everything
  everywhere.set({}, {});
  EXPECT_TRUE(everywhere.bodies_hold(Aabb::from_min_max({0, 0, 0}, {1, 1, 1})));
}

}  // namespace
}  // namespace cellwatch
