#include "kernels/distance.h"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "kernels/intersect.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/fcl_oracle.h"
#include "tests/kernels/polytope_oracles.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::Rng;
using testing::uniform;

constexpr double kDistTol = kDistanceTolerance;
// distance() may call polytopes this close "touching" (its contact band is 1e-7 m; libccd's GJK,
// which decided this until December 2026, about 1.5e-8 m / size, sizes here at least 0.1 m): such
// pairs may be reported as overlapping.
constexpr double kContact = 2e-7;

ConvexPolytope aabb(const Vec3& lo, const Vec3& hi) { return ConvexPolytope::box(Aabb::from_min_max(lo, hi)); }

// --- analytic boxes ---

TEST(Distance, SeparatedBoxesAreExact) {
  const auto a = aabb({0, 0, 0}, {1, 1, 1});
  struct Case {
    ConvexPolytope b;
    double expected;
  };
  const Case cases[] = {
      {aabb({1.5, 0.2, 0.3}, {2, 0.8, 0.9}), 0.5},                      // face-face, parallel
      {aabb({1.25, -2, -2}, {3, 3, 3}), 0.25},                          // face-face, b covers a's face
      {aabb({2, 3, 1}, {3, 4, 2}), std::sqrt(1.0 + 4.0)},               // edge-edge
      {aabb({2, 3, 4}, {3, 4, 5}), std::sqrt(1.0 + 4.0 + 9.0)},         // vertex-vertex
      {aabb({0.2, 0.3, -0.75}, {0.4, 0.5, -0.1}), 0.1},                 // below
      {aabb({1, 1, 3}, {2, 2, 4}), 2.0},                                // faces meeting at a corner (FCL stops at sqrt 5)
      {aabb({1, 0, 3}, {2, 1, 4}), 2.0},                                // ... at an edge
      {aabb({0, 1, 2}, {1, 2, 3}), 1.0},
  };
  for (const auto& [b, expected] : cases) {
    for (int order = 0; order < 2; ++order) {
      const DistanceResult r = order ? distance(b, a) : distance(a, b);
      ASSERT_EQ(r.status, DistanceStatus::separated);
      EXPECT_NEAR(r.distance, expected, 1e-12);
      EXPECT_NEAR(norm(r.point_b - r.point_a), r.distance, 1e-12);
      EXPECT_TRUE((order ? b : a).contains(r.point_a, 1e-12));
      EXPECT_TRUE((order ? a : b).contains(r.point_b, 1e-12));
      EXPECT_EQ(overlap(a, b), OverlapStatus::disjoint);
    }
  }
}

TEST(Distance, RotatedBoxEdgeToFace) {
  // A cube standing on one edge above another cube's top face, 0.3 away.
  const auto a = aabb({-1, -1, -1}, {1, 1, 0});
  const auto b = ConvexPolytope::box(Pose{Mat3::from_rpy(std::numbers::pi / 4, 0, 0), {0, 0, 0.3 + std::sqrt(0.5)}}, {1, 1, 1});
  const DistanceResult r = distance(a, b);
  ASSERT_EQ(r.status, DistanceStatus::separated);
  EXPECT_NEAR(r.distance, 0.3, 1e-12);
}

TEST(Distance, OverlapAndTouchingWithinTolerance) {
  const auto a = aabb({0, 0, 0}, {1, 1, 1});
  const ConvexPolytope partners[] = {
      aabb({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}),                  // overlapping
      aabb({1, 0, 0}, {2, 1, 1}),                              // sharing a face
      aabb({1 + 0.5 * kDistTol, 0, 0}, {2, 1, 1}),                 // within the tolerance
      aabb({1, 1, 1}, {2, 2, 2}),                              // sharing a corner
      aabb({-2, -2, -2}, {3, 3, 3}),                           // holding a
  };
  for (const ConvexPolytope& b : partners) {
    EXPECT_EQ(distance(a, b).status, DistanceStatus::overlapping) << b.bounds().min.x;
    EXPECT_EQ(distance(a, b).distance, 0);
    EXPECT_EQ(overlap(a, b), OverlapStatus::overlapping);
    EXPECT_EQ(overlap(b, a), OverlapStatus::overlapping);
  }
  // Beyond libccd's contact distance: separated, by the gap.
  const auto b = aabb({1 + kContact, 0, 0}, {2, 1, 1});
  const DistanceResult r = distance(a, b);
  ASSERT_EQ(r.status, DistanceStatus::separated);
  EXPECT_NEAR(r.distance, kContact, 1e-15);
  EXPECT_EQ(overlap(a, b), OverlapStatus::disjoint);
}

TEST(Distance, EmptyOrNonFiniteInputFails) {
  const auto a = aabb({0, 0, 0}, {1, 1, 1});
  ConvexPolytope bad_storage = a;
  bad_storage.transform(Pose::translation({std::numeric_limits<double>::quiet_NaN(), 0, 0}));
  const ConvexPolytope& bad = bad_storage;
  const ConvexPolytope empty;
  const ConvexPolytope huge = aabb({0, 0, 0}, {2 * kMaxCoordinate, 1, 1});
  for (const ConvexPolytope* other_ptr : {&bad, &empty, &huge}) {
    const ConvexPolytope& other = *other_ptr;
    EXPECT_EQ(distance(a, other).status, DistanceStatus::failed);
    EXPECT_EQ(distance(other, a).status, DistanceStatus::failed);
    EXPECT_EQ(overlap(a, other), OverlapStatus::failed);
    EXPECT_EQ(penetration(other, a).status, OverlapStatus::failed);
  }
}

TEST(Penetration, AlignedBoxesAlongOneAxis) {
  const auto a = aabb({0, 0, 0}, {1, 1, 1});
  const auto b = aabb({0.9, 0.25, 0.25}, {1.9, 0.75, 0.75});  // b pokes 0.1 into a's +x face
  const Penetration p = penetration(a, b);
  ASSERT_EQ(p.status, OverlapStatus::overlapping);
  EXPECT_NEAR(p.depth, 0.1, 1e-9);
  EXPECT_NEAR(p.direction.x, -1, 1e-9);  // a moves away from b
  EXPECT_TRUE(a.contains(p.position, 1e-9) && b.contains(p.position, 1e-9));
  EXPECT_EQ(penetration(a, aabb({2, 0, 0}, {3, 1, 1})).status, OverlapStatus::disjoint);
}

TEST(Distance, StatusNames) {
  EXPECT_STREQ(to_string(DistanceStatus::separated), "separated");
  EXPECT_STREQ(to_string(DistanceStatus::overlapping), "overlapping");
  EXPECT_STREQ(to_string(DistanceStatus::failed), "failed");
  EXPECT_STREQ(to_string(OverlapStatus::disjoint), "disjoint");
  EXPECT_STREQ(to_string(OverlapStatus::overlapping), "overlapping");
  EXPECT_STREQ(to_string(OverlapStatus::failed), "failed");
}

// --- random property suites ---

// Moves b along u so that its support gap to a along u is `gap` (the exact distance is then at
// least `gap`; the oracle says how much).
ConvexPolytope place_at_gap(const ConvexPolytope& a, const ConvexPolytope& b, const Vec3& u, double gap) {
  double amax = -1e300, bmin = 1e300;
  for (const Vec3& v : a.vertices()) amax = std::max(amax, dot(v, u));
  for (const Vec3& v : b.vertices()) bmin = std::min(bmin, dot(v, u));
  return testing::translated(b, (gap - (bmin - amax)) * u);
}

struct DistanceTally {
  int separated = 0, overlapping = 0, lower_bound_used = 0;
};

// All distance properties against the exact feature-pair oracle and dense surface samples.
void check_distance(const ConvexPolytope& a, const ConvexPolytope& b, Rng& rng, DistanceTally& tally) {
  const DistanceResult ab = distance(a, b), ba = distance(b, a);
  const OverlapStatus o = overlap(a, b);
  const double exact = testing::exact_distance(a, b);
  ASSERT_NE(ab.status, DistanceStatus::failed);
  ASSERT_NE(ba.status, DistanceStatus::failed);
  // Zero exactly when overlap() says overlapping, in both orders.
  EXPECT_EQ(ab.status == DistanceStatus::overlapping, o == OverlapStatus::overlapping);
  EXPECT_EQ(ba.status == DistanceStatus::overlapping, overlap(b, a) == OverlapStatus::overlapping);
  // Overlapping only when (nearly) in contact; the orders agree except in the contact band.
  if (ab.status != ba.status) {
    EXPECT_LE(exact, kContact);
  }
  if (ab.status == DistanceStatus::overlapping || ba.status == DistanceStatus::overlapping) {
    ++tally.overlapping;
    EXPECT_EQ(ab.status == DistanceStatus::overlapping ? ab.distance : ba.distance, 0);
    EXPECT_LE(exact, kContact) << "reported overlapping, exact distance " << exact;
    return;
  }
  if (exact > kContact) {
    EXPECT_EQ(ab.status, DistanceStatus::separated);
  }
  ++tally.separated;
  // Conservative: never more than the true distance plus the tolerance; certified above it.
  EXPECT_GT(ab.distance, kDistTol);
  EXPECT_LE(ab.distance, exact + kDistTol);
  EXPECT_LE(ba.distance, exact + kDistTol);
  EXPECT_NEAR(ab.distance, ba.distance, 2 * kDistTol);
  // ... and tight: GJK's closest points, certified (the lower bound only where GJK stalled).
  if (norm(ab.point_b - ab.point_a) > ab.distance + 1e-15) ++tally.lower_bound_used;
  EXPECT_NEAR(ab.distance, exact, kDistTol + 1e-12 * (1 + exact));
  EXPECT_TRUE(a.contains(ab.point_a, 1e-9));
  EXPECT_TRUE(b.contains(ab.point_b, 1e-9));
  EXPECT_GE(norm(ab.point_b - ab.point_a), ab.distance - 1e-12);
  // Brute force over dense samples of both surfaces bounds the distance from above.
  const auto sa = testing::surface_samples(rng, a, 300), sb = testing::surface_samples(rng, b, 300);
  double brute = 1e300;
  for (const Vec3& p : sa) {
    for (const Vec3& q : sb) brute = std::min(brute, squared_norm(p - q));
  }
  EXPECT_LE(ab.distance, std::sqrt(brute) + kDistTol);
  EXPECT_GE(std::sqrt(brute), exact - 1e-12);  // the oracle is a lower bound of any sample pair
}

TEST(Distance, RandomPairsAgainstExactOracle) {
  auto rng = testing::test_rng();
  DistanceTally tally;
  const int cases = testing::property_cases(1000);
  for (int i = 0; i < cases; ++i) {
    const auto a = testing::random_polytope(rng, {}, uniform(rng, 0.2, 2));
    const auto b = testing::random_polytope(rng, testing::uniform_in_box(rng, Aabb::from_center_size({}, {2, 2, 2})), uniform(rng, 0.2, 2));
    check_distance(a, b, rng, tally);
    if (::testing::Test::HasFailure()) break;
  }
  std::printf("  %d separated, %d overlapping, lower bound reported %d times\n", tally.separated, tally.overlapping,
              tally.lower_bound_used);
  EXPECT_GT(tally.separated, cases / 5);
  EXPECT_GT(tally.overlapping, cases / 10);
}

TEST(Distance, NearTouchingAndParallelFacesAgainstExactOracle) {
  auto rng = testing::test_rng();
  DistanceTally tally;
  const double gaps[] = {1e-2, 1e-4, 1e-6, 1e-7, 2e-8, 1e-8, 3e-9, 1e-9, 5e-10, 1e-12, 0, -1e-9, -1e-6};
  for (int i = 0; i < testing::property_cases(1300); ++i) {
    const double gap = gaps[i % 13];
    ConvexPolytope a, b;
    Vec3 u;
    if (i % 3 == 0) {
      // Axis-aligned boxes: parallel faces, GJK's degenerate case.
      a = aabb({0, 0, 0}, {uniform(rng, 0.1, 2), uniform(rng, 0.1, 2), uniform(rng, 0.1, 2)});
      const Vec3 lo{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
      b = aabb(lo, lo + Vec3{uniform(rng, 0.1, 2), uniform(rng, 0.1, 2), uniform(rng, 0.1, 2)});
      u = Vec3{};
      u[i % 2 ? 0 : 2] = 1;
    } else {
      a = testing::random_polytope(rng, {}, 1);
      b = testing::random_polytope(rng, {}, 1);
      u = i % 3 == 1 ? a.plane(0).normal : testing::uniform_on_sphere(rng);  // face normals give face contact
    }
    b = place_at_gap(a, b, u, gap);
    check_distance(a, b, rng, tally);
    if (::testing::Test::HasFailure()) {
      std::printf("failed at case %d, gap %g\n", i, gap);
      break;
    }
  }
  std::printf("  %d separated, %d overlapping, lower bound reported %d times\n", tally.separated, tally.overlapping,
              tally.lower_bound_used);
}

// Aligned grid boxes: FCL's GJK stops early on some of them.
TEST(Distance, AlignedGridBoxesAgainstExactOracle) {
  auto rng = testing::test_rng();
  DistanceTally tally;
  const int cases = testing::property_cases(1000);
  for (int i = 0; i < cases; ++i) {
    ConvexPolytope a = testing::grid_box(rng), b = testing::grid_box(rng);
    if (i % 2) {
      const Pose X{testing::random_rotation(rng), testing::uniform_in_box(rng, Aabb::from_center_size({}, {9, 9, 9}))};
      a.transform(X);  // the same rigid motion keeps every tie
      b.transform(X);
    }
    check_distance(a, b, rng, tally);
    if (::testing::Test::HasFailure()) break;
  }
  std::printf("  %d separated, %d overlapping, lower bound reported %d times\n", tally.separated, tally.overlapping,
              tally.lower_bound_used);
  EXPECT_EQ(tally.lower_bound_used, 0);
  EXPECT_GT(tally.separated, cases / 5);
}

TEST(Distance, OwnGjkAgreesWithFclAndTheExactDistance) {
  // The GJK is validated against FCL's wherever FCL is right, and against the exact distance
  // everywhere (including where FCL stops early).
  auto rng = testing::test_rng();
  int compared = 0, fcl_early = 0;
  for (int i = 0; i < testing::property_cases(2000); ++i) {
    ConvexPolytope a, b;
    if (i % 2) {
      a = testing::grid_box(rng), b = testing::grid_box(rng);
    } else {
      a = testing::random_polytope(rng, {}, 1);
      b = testing::random_polytope(rng, testing::uniform_in_box(rng, Aabb::from_center_size({}, {3, 3, 3})), 1);
    }
    const double exact = testing::exact_distance(a, b);
    if (exact < 1e-6) continue;
    const DistanceResult own = detail::own_gjk(a, b);
    const testing::FclDistance fcl = testing::fcl_gjk_distance(a, b);
    ASSERT_EQ(own.status, DistanceStatus::separated);
    ASSERT_TRUE(fcl.separated);
    ++compared;
    EXPECT_NEAR(own.distance, exact, kDistTol + 1e-12 * exact);
    EXPECT_NEAR(norm(own.point_b - own.point_a), own.distance, 1e-15);
    EXPECT_TRUE(a.contains(own.point_a, 1e-9) && b.contains(own.point_b, 1e-9));
    EXPECT_GE(fcl.distance, exact - 1e-12);
    if (fcl.distance > exact + kDistTol) {
      ++fcl_early;
    } else {
      EXPECT_NEAR(own.distance, fcl.distance, 2 * kDistTol);
    }
    if (::testing::Test::HasFailure()) break;
  }
  std::printf("  %d separated pairs, FCL's GJK stopped early on %d\n", compared, fcl_early);
  // About 60 % of the pairs are separated; a quarter of the cases is the floor at any scale.
  EXPECT_GT(compared, testing::property_cases(2000) / 4);
}

TEST(Distance, OverlapAgreesWithIntersectionVolume) {
  // Where the clipper finds a solid intersection, the polytopes overlap; where it finds none, they
  // do not.
  auto rng = testing::test_rng();
  PolytopeClipper clipper;
  ConvexPolytope out;
  for (int i = 0; i < testing::property_cases(1000); ++i) {
    const auto a = testing::random_polytope(rng, {}, 1);
    const auto b = testing::random_polytope(rng, testing::uniform_in_box(rng, Aabb::from_center_size({}, {1.5, 1.5, 1.5})), 1);
    const bool hit = clipper.intersect(a, b, out, 0);
    const OverlapStatus o = overlap(a, b);
    if (!hit) {
      EXPECT_EQ(o, OverlapStatus::disjoint);
    } else if (out.volume() > 1e-9) {
      EXPECT_EQ(o, OverlapStatus::overlapping);
    }
  }
}

TEST(Penetration, RandomOverlapsSeparateAlongTheReportedDirection) {
  auto rng = testing::test_rng();
  int checked = 0;
  const int cases = testing::property_cases(1000);
  for (int i = 0; i < cases; ++i) {
    const auto a = testing::random_polytope(rng, {}, 1);
    const auto b = testing::random_polytope(rng, testing::uniform_in_box(rng, Aabb::from_center_size({}, {1, 1, 1})), 1);
    const Penetration p = penetration(a, b);
    ASSERT_NE(p.status, OverlapStatus::failed);
    ASSERT_EQ(p.status, overlap(a, b));
    if (p.status != OverlapStatus::overlapping) continue;
    ++checked;
    EXPECT_NEAR(norm(p.direction), 1, 1e-12);
    EXPECT_GE(p.depth, 0);
    // Never below the minimum translation distance (separating-axis oracle).
    EXPECT_GE(p.depth, testing::sat_penetration_depth(a, b) - 1e-6);
    // Moving a by the depth along the direction brings them to contact: a little more separates.
    const auto moved = testing::translated(a, (p.depth + 1e-5) * p.direction);
    EXPECT_GT(testing::exact_distance(moved, b), 0) << "depth " << p.depth;
    if (p.depth > 1e-4) {
      EXPECT_EQ(testing::exact_distance(testing::translated(a, (p.depth - 1e-5) * p.direction), b), 0);
    }
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(checked, cases / 10);
}

TEST(Distance, NoAllocation) {
  auto rng = testing::test_rng();
  const auto a = testing::random_polytope(rng, {}, 1, testing::Shape::sphere_hull);
  const auto b = testing::random_polytope(rng, {2, 0, 0}, 1, testing::Shape::sphere_hull);
  const auto c = testing::random_polytope(rng, {0.3, 0, 0}, 1, testing::Shape::box);
  distance(a, b);
  penetration(a, c);
  const auto before = testing::allocation_count();
  double sum = distance(a, b).distance + distance(a, c).distance + penetration(a, c).depth;
  sum += overlap(a, b) == OverlapStatus::disjoint;
  EXPECT_EQ(testing::allocation_count(), before);
  EXPECT_GT(sum, 0);
}

}  // namespace
}  // namespace cellwatch
