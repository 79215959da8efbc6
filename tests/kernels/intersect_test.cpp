#include "kernels/intersect.h"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/polytope_oracles.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::Rng;
using testing::uniform;

constexpr double kTol = kClipTolerance;

double scale_of(const ConvexPolytope& a, const ConvexPolytope& b) {
  Aabb box = a.bounds();
  box.extend(b.bounds());
  return std::max({norm(box.size()), norm(box.center()), 1e-3});
}

// The point of `a ∪ b`'s samples that lies deepest inside both, or the result's centroid, as the
// interior point for qhull's halfspace intersection. Returns its depth (min slack over planes).
double best_interior(const ConvexPolytope& a, const ConvexPolytope& b, std::span<const Vec3> candidates, Vec3& best) {
  double depth = -std::numeric_limits<double>::infinity();
  for (const Vec3& p : candidates) {
    const double d = -std::max(a.max_plane_distance(p), b.max_plane_distance(p));
    if (d > depth) depth = d, best = p;
  }
  return depth;
}

struct Tally {
  int cases = 0, empty = 0, volume_compared = 0, thin = 0;
};

// Every property of intersect(a, b) against the oracles: validity, vertices in both inputs,
// containment of every sampled point of a ∩ b (by the result's planes and by qhull's hull of its
// vertices), emptiness only when an exact search finds them apart, and qhull's volume.
void check_intersection(const ConvexPolytope& a, const ConvexPolytope& b, Rng& rng, Tally& tally) {
  static PolytopeClipper clipper;  // reused across cases, as in fusion
  ConvexPolytope out;
  const bool nonempty = clipper.intersect(a, b, out);
  ++tally.cases;
  ASSERT_EQ(nonempty, !out.empty());
  const double scale = scale_of(a, b);
  const double round = 1e-12 * scale;

  // Samples: uniform in the boxes' overlap, plus both surfaces and vertex sets (the boundary of the
  // intersection is where clippers go wrong).
  std::vector<Vec3> samples;
  const Aabb region = a.bounds().intersection(b.bounds());
  if (!region.empty()) {
    for (int i = 0; i < 3000; ++i) samples.push_back(testing::uniform_in_box(rng, region));
  }
  for (const Vec3& p : testing::surface_samples(rng, a, 500)) samples.push_back(p);
  for (const Vec3& p : testing::surface_samples(rng, b, 500)) samples.push_back(p);

  testing::QhullHull vrep;
  if (nonempty) vrep = testing::qhull_hull(out.vertices());
  int inside_both = 0;
  for (const Vec3& p : samples) {
    if (!(a.contains(p) && b.contains(p))) continue;
    ++inside_both;
    ASSERT_TRUE(nonempty) << "a point of a ∩ b but the result is empty";
    ASSERT_TRUE(out.contains(p)) << "by " << out.max_plane_distance(p);
    if (!vrep.planes.empty()) {
      ASSERT_LE(testing::max_plane_distance(vrep.planes, p), round) << "vertex hull misses a point";
    }
  }
  if (!nonempty) {
    ++tally.empty;
    EXPECT_GT(testing::exact_distance(a, b), 0.0) << "empty result for touching or overlapping polytopes";
    return;
  }
  ASSERT_EQ(out.validate(4 * kTol), "");
  for (const Vec3& v : out.vertices()) {
    ASSERT_LE(a.max_plane_distance(v), 1.5 * kTol + round);
    ASSERT_LE(b.max_plane_distance(v), 1.5 * kTol + round);
  }
  // The faces are planar to within the on band (t/2 either side), so the two volumes differ by
  // at most that times the area.
  if (vrep.planes.size() >= 4) {
    EXPECT_NEAR(vrep.volume, out.volume(), 1e-9 * out.volume() + kTol * testing::surface_area(out));
  }

  // Volume: never below the exact one, above it by at most the pushed-out planes' sliver.
  samples.push_back(out.centroid());
  Vec3 interior;
  const double depth = best_interior(a, b, samples, interior);
  if (depth < 1e-7 * scale) {
    ++tally.thin;
    EXPECT_LE(out.volume(), 1e-6 * scale * testing::surface_area(out) + 1.5 * kTol * testing::surface_area(out));
    return;
  }
  std::vector<Plane> planes(a.planes().begin(), a.planes().end());
  planes.insert(planes.end(), b.planes().begin(), b.planes().end());
  const double exact = testing::qhull_halfspace_volume(planes, interior);
  ASSERT_FALSE(std::isnan(exact));
  ++tally.volume_compared;
  const double slack = 1.5 * kTol * testing::surface_area(out) * 1.01 + 1e-10 * exact + round * round * scale;
  EXPECT_GE(out.volume(), exact - 1e-10 * exact - round * round * scale);
  EXPECT_LE(out.volume(), exact + slack);
}

void report(const Tally& t) {
  std::printf("  %d cases: %d empty, %d compared with qhull, %d thin\n", t.cases, t.empty, t.volume_compared, t.thin);
}

// --- analytic boxes ---

TEST(Intersect, OverlappingBoxesAreExact) {
  const auto a = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {2, 3, 4}));
  const auto b = ConvexPolytope::box(Aabb::from_min_max({1, -1, 1}, {5, 2, 2}));
  ConvexPolytope out;
  ASSERT_TRUE(intersect(a, b, out));
  EXPECT_EQ(out.validate(4 * kTol), "");
  EXPECT_EQ(out.vertices().size(), 8u);
  EXPECT_EQ(out.face_count(), 6);
  // [1,2] x [0,2] x [1,2]: b (the smaller box, so the one clipped) cut by a's two planes that
  // pass through it (x <= 2, y >= 0), each pushed out by the tolerance; b's own faces stay exact.
  ASSERT_TRUE(clips_first(b, a));
  EXPECT_NEAR(out.volume(), (1 + kTol) * (2 + kTol) * 1, 1e-15);
  EXPECT_GE(out.volume(), 2.0);
  const Aabb box = out.bounds();
  EXPECT_NEAR(box.min.x, 1, 1e-15);
  EXPECT_NEAR(box.max.x, 2 + kTol, 1e-15);
  EXPECT_NEAR(box.min.y, -kTol, 1e-15);
  EXPECT_NEAR(box.max.y, 2, 1e-15);
  EXPECT_NEAR(box.min.z, 1, 1e-15);
  EXPECT_NEAR(box.max.z, 2, 1e-15);
}

TEST(Intersect, DisjointBoxesAreEmpty) {
  const auto a = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  for (const Vec3& shift : {Vec3{1.5, 0, 0}, Vec3{0, -1.01, 0}, Vec3{1 + 3 * kTol, 0, 0}}) {
    ConvexPolytope out = a;
    EXPECT_FALSE(intersect(a, testing::translated(a, shift), out));
    EXPECT_TRUE(out.empty());
  }
  // Rotated so that the bounding boxes overlap but a plane of b separates them.
  const auto b = ConvexPolytope::box(Pose{Mat3::from_rpy(0, 0, std::numbers::pi / 4), {1.75, 1.75, 0.5}}, {1, 1, 1});
  ConvexPolytope out;
  EXPECT_FALSE(intersect(a, b, out));
}

TEST(Intersect, NestedAndIdenticalBoxes) {
  const auto a = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  const auto inner = ConvexPolytope::box(Aabb::from_min_max({0.2, 0.3, 0.4}, {0.5, 0.6, 0.7}));
  ConvexPolytope out;
  ASSERT_TRUE(intersect(a, inner, out));
  EXPECT_NEAR(out.volume(), 0.027, 1e-15);
  ASSERT_TRUE(intersect(inner, a, out));
  EXPECT_NEAR(out.volume(), 0.027, 1e-15);
  ASSERT_TRUE(intersect(a, a, out));
  EXPECT_NEAR(out.volume(), 1.0, 1e-15);
  EXPECT_EQ(out.validate(4 * kTol), "");
}

TEST(Intersect, FaceTouchingBoxesGiveASliver) {
  const auto a = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  for (double gap : {0.0, 1e-13, 0.25 * kTol}) {
    const auto b = ConvexPolytope::box(Aabb::from_min_max({1 + gap, 0.5, 0.5}, {2, 2, 2}));
    ConvexPolytope out;
    ASSERT_TRUE(intersect(a, b, out)) << gap;
    EXPECT_EQ(out.validate(4 * kTol), "");
    // The shared square [0.5,1]^2 on x = 1, thickened by what the tolerance allows.
    EXPECT_GT(out.volume(), 0);
    EXPECT_LE(out.volume(), 0.25 * 1.5 * kTol * 1.001);
    for (const Vec3& p : {Vec3{1, 0.5, 0.5}, Vec3{1, 1, 1}, Vec3{1, 0.75, 0.6}}) EXPECT_TRUE(out.contains(p));
  }
}

TEST(Intersect, SharedEdgeGivesASliverAroundTheEdge) {
  const auto a = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  // b: the same cube rotated by 45 degrees about a's edge x = 1, y = 1, so that they share it.
  for (double angle : {std::numbers::pi / 2, 3 * std::numbers::pi / 4, std::numbers::pi}) {
    const Pose X = Pose::translation({1, 1, 0}) * Pose{Mat3::from_axis_angle({0, 0, 1}, angle), {}} *
                   Pose::translation({-1, -1, 0});
    const auto b = a.transformed(X);
    ConvexPolytope out;
    ASSERT_TRUE(intersect(a, b, out)) << angle;
    EXPECT_EQ(out.validate(4 * kTol), "");
    EXPECT_LE(out.volume(), 1e-8);
    for (double z : {0.0, 0.3, 1.0}) EXPECT_TRUE(out.contains({1, 1, z}));
  }
}

TEST(Intersect, CoplanarFacesAreKeptOnce) {
  const auto a = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  const auto b = ConvexPolytope::box(Aabb::from_min_max({0.5, 0, 0}, {1.5, 1, 1}));  // shares 4 planes
  ConvexPolytope out;
  ASSERT_TRUE(intersect(a, b, out));
  EXPECT_EQ(out.validate(4 * kTol), "");
  EXPECT_EQ(out.face_count(), 6);
  EXPECT_EQ(out.vertices().size(), 8u);
  EXPECT_NEAR(out.volume(), 0.5 + kTol, 1e-14);
}

// --- clip() on its own ---

TEST(Clip, DiagonalPlaneThroughEdgesMakesATriangularPrism) {
  auto p = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  PolytopeClipper clipper;
  // x + y <= 1 passes through two vertical edges: those vertices are on the plane and kept as is.
  ASSERT_TRUE(clipper.clip(p, Plane{normalized(Vec3{1, 1, 0}), 1 / std::sqrt(2.0)}, 0));
  EXPECT_EQ(p.validate(1e-12), "");
  EXPECT_EQ(p.vertices().size(), 6u);
  EXPECT_EQ(p.face_count(), 5);
  EXPECT_NEAR(p.volume(), 0.5, 1e-15);
}

TEST(Clip, PlanesAtFacesAndBeyond) {
  const auto box = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  PolytopeClipper clipper;
  ConvexPolytope p = box;
  EXPECT_TRUE(clipper.clip(p, Plane{{0, 0, 1}, 1}));  // coincides with the top face
  EXPECT_EQ(p.vertices().size(), 8u);
  EXPECT_NEAR(p.volume(), 1, 1e-15);
  EXPECT_TRUE(clipper.clip(p, Plane{{0, 0, -1}, 0.5}));  // misses
  EXPECT_NEAR(p.volume(), 1, 1e-15);
  EXPECT_TRUE(clipper.clip(p, Plane{{0, 0, 1}, 0.25}));
  EXPECT_NEAR(p.volume(), 0.25 + kTol, 1e-15);
  EXPECT_EQ(p.validate(4 * kTol), "");
  // Just below the bottom face: a sliver remains while the face is more than half the tolerance
  // inside the pushed plane; beyond that, nothing.
  p = box;
  EXPECT_TRUE(clipper.clip(p, Plane{{0, 0, 1}, -0.4 * kTol}));
  EXPECT_EQ(p.validate(4 * kTol), "");
  EXPECT_LE(p.volume(), 0.6 * kTol * 1.001);
  p = box;
  EXPECT_FALSE(clipper.clip(p, Plane{{0, 0, 1}, -0.6 * kTol}));
  EXPECT_TRUE(p.empty());
  EXPECT_FALSE(clipper.clip(p, Plane{{0, 0, 1}, 10}));  // empty stays empty
}

TEST(Clip, CornerThroughAVertexAndNonFinitePlanes) {
  const auto box = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  PolytopeClipper clipper;
  ConvexPolytope p = box;
  // Cuts off the corner (1,1,1) with a plane through (1,1,0), (1,0,1), (0,1,1).
  ASSERT_TRUE(clipper.clip(p, Plane{normalized(Vec3{1, 1, 1}), 2 / std::sqrt(3.0)}, 0));
  EXPECT_EQ(p.validate(1e-12), "");
  EXPECT_NEAR(p.volume(), 1 - 1.0 / 6, 1e-15);
  EXPECT_EQ(p.vertices().size(), 7u);
  for (const Plane& bad : {Plane{{std::numeric_limits<double>::quiet_NaN(), 0, 0}, 0}, Plane{{0, 0, 0}, 0}, Plane{{0, 0, 1}, std::numeric_limits<double>::quiet_NaN()}}) {
    ConvexPolytope q = box;
    EXPECT_TRUE(clipper.clip(q, bad));
    EXPECT_NEAR(q.volume(), 1, 1e-15);
  }
}

TEST(Clip, ToABoxMatchesTheIntersectionWithTheBox) {
  // Oracle: intersect() with the box as a polytope. Empty boxes empty the polytope.
  auto rng = testing::test_rng();
  PolytopeClipper clipper;
  for (int i = 0; i < testing::property_cases(300); ++i) {
    const ConvexPolytope p = testing::random_polytope(rng, {0, 0, 0}, 1.0);
    const Vec3 c = testing::uniform_in_box(rng, Aabb::from_center_size({}, {2, 2, 2}));
    const Aabb box = Aabb::from_center_size(c, {uniform(rng, 0.1, 2), uniform(rng, 0.1, 2), uniform(rng, 0.1, 2)});
    ConvexPolytope clipped = p, expected;
    const bool nonempty = clipper.clip(clipped, box);
    ASSERT_EQ(nonempty, clipper.intersect(p, ConvexPolytope::box(box), expected)) << i;
    if (!nonempty) continue;
    EXPECT_NEAR(clipped.volume(), expected.volume(), 1e-9) << i;
    EXPECT_EQ(clipped.validate(4 * kTol), "");
  }
  ConvexPolytope q = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  EXPECT_FALSE(clipper.clip(q, Aabb{}));
  EXPECT_TRUE(q.empty());
}

TEST(Clip, InputNotConvexWithinTheToleranceIsLeftUnchanged) {
  // A unit cube whose top face is a shallow inverted pyramid: its centre is dented 3 nm down. A
  // plane 1 nm below the top (after the push) keeps the dent's tip but cuts the corners around
  // it, which would leave an island; both attempts fail the topology check and the polytope is
  // returned unchanged (a superset of the exact cut, so still conservative).
  ConvexPolytope p;
  for (int i = 0; i < 8; ++i) p.add_vertex({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  const int c = p.add_vertex({0.5, 0.5, 1 - 3e-9});
  p.add_face({0, 4, 6, 2});
  p.add_face({1, 3, 7, 5});
  p.add_face({0, 1, 5, 4});
  p.add_face({2, 6, 7, 3});
  p.add_face({0, 2, 3, 1});
  p.add_face({4, 5, c});
  p.add_face({5, 7, c});
  p.add_face({7, 6, c});
  p.add_face({6, 4, c});
  ASSERT_EQ(p.validate(1e-8), "");
  const double before = p.volume();
  PolytopeClipper clipper;
  ConvexPolytope q = p;
  EXPECT_TRUE(clipper.clip(q, Plane{{0, 0, 1}, 1 - 2e-9}));
  EXPECT_EQ(q.vertices().size(), 9u);
  EXPECT_EQ(q.volume(), before);
  // Within an intersection, the failed cut is rolled back and the other planes still cut.
  const auto box = ConvexPolytope::box(Aabb::from_min_max({0.25, -1, -1}, {0.75, 2, 1 - 2e-9 - kTol}));
  ConvexPolytope out;
  ASSERT_TRUE(clipper.intersect(p, box, out));
  EXPECT_EQ(out.validate(1e-8), "");
  EXPECT_NEAR(out.volume(), 0.5, 1e-8);  // x cut to [0.25, 0.75]; the top kept (the dent)
  for (const Vec3& v : out.vertices()) EXPECT_TRUE(v.x >= 0.25 - kTol && v.x <= 0.75 + kTol);
}

// --- random property suites ---

TEST(Clip, RandomPlanesAgainstQhull) {
  auto rng = testing::test_rng();
  PolytopeClipper clipper;
  int cut = 0;
  const int cases = testing::property_cases(1000);
  for (int i = 0; i < cases; ++i) {
    const ConvexPolytope p = testing::random_polytope(rng, testing::uniform_in_box(rng, Aabb::from_center_size({}, {4, 4, 4})), 1.5);
    const Vec3 n = testing::uniform_on_sphere(rng);
    // Through a random point of the box, or exactly through a vertex (the hard case).
    const Vec3 through = i % 3 == 0 ? p.vertices()[static_cast<size_t>(uniform(rng, 0, p.vertices().size() - 1))]
                                    : testing::uniform_in_box(rng, p.bounds());
    const Plane plane{n, dot(n, through)};
    ConvexPolytope q = p;
    const bool left = clipper.clip(q, plane);
    const double scale = std::max(norm(p.bounds().size()), norm(p.bounds().center()));
    std::vector<Vec3> samples = testing::surface_samples(rng, p, 1000);
    for (int k = 0; k < 2000; ++k) samples.push_back(testing::uniform_in_box(rng, p.bounds()));
    for (const Vec3& s : samples) {
      if (p.contains(s) && plane.signed_distance(s) <= 0) {
        ASSERT_TRUE(left);
        ASSERT_TRUE(q.contains(s));
      }
    }
    if (!left) continue;
    ++cut;
    ASSERT_EQ(q.validate(4 * kTol), "");
    for (const Vec3& v : q.vertices()) {
      ASSERT_LE(p.max_plane_distance(v), 1e-12 * scale);
      ASSERT_LE(plane.signed_distance(v), 1.5 * kTol + 1e-12 * scale);
    }
    std::vector<Plane> planes(p.planes().begin(), p.planes().end());
    planes.push_back(plane);
    samples.push_back(q.centroid());
    Vec3 interior;
    double depth = -1;
    for (const Vec3& s : samples) {
      const double d = -std::max(p.max_plane_distance(s), plane.signed_distance(s));
      if (d > depth) depth = d, interior = s;
    }
    if (depth < 1e-6 * scale) continue;
    const double exact = testing::qhull_halfspace_volume(planes, interior);
    ASSERT_FALSE(std::isnan(exact));
    EXPECT_GE(q.volume(), exact * (1 - 1e-10));
    EXPECT_LE(q.volume(), exact * (1 + 1e-10) + 1.5 * kTol * testing::surface_area(q) * 1.01);
  }
  EXPECT_GT(cut, cases / 3);
}

TEST(Intersect, RandomPairsAgainstOracles) {
  auto rng = testing::test_rng();
  Tally tally;
  for (int i = 0; i < testing::property_cases(1000); ++i) {
    const double size = uniform(rng, 0.2, 2);
    const auto a = testing::random_polytope(rng, {0, 0, 0}, size);
    const auto b = testing::random_polytope(rng, testing::uniform_in_box(rng, Aabb::from_center_size({}, Vec3{1, 1, 1} * size)), uniform(rng, 0.2, 2));
    check_intersection(a, b, rng, tally);
    if (::testing::Test::HasFailure()) break;
  }
  report(tally);
  EXPECT_LT(tally.thin, tally.cases / 10);
  EXPECT_GT(tally.volume_compared, tally.cases / 2);
}

TEST(Intersect, AlignedGridBoxesAgainstOracles) {
  // Exact ties: shared and parallel face planes, edges on edges, corners on faces.
  auto rng = testing::test_rng();
  Tally tally;
  for (int i = 0; i < testing::property_cases(1000); ++i) {
    ConvexPolytope a = testing::grid_box(rng), b = testing::grid_box(rng);
    if (i % 2) {
      const Pose X{testing::random_rotation(rng), testing::uniform_in_box(rng, Aabb::from_center_size({}, {9, 9, 9}))};
      a.transform(X);
      b.transform(X);
    }
    check_intersection(a, b, rng, tally);
    if (::testing::Test::HasFailure()) break;
  }
  report(tally);
}

TEST(Intersect, RandomHundredVertexPolytopesAgainstOracles) {
  auto rng = testing::test_rng();
  Tally tally;
  for (int i = 0; i < testing::property_cases(300); ++i) {
    const auto a = testing::hull_of(testing::sphere_cloud(rng, 100, {}, 1));
    const auto b = testing::hull_of(testing::sphere_cloud(rng, 100, testing::uniform_in_box(rng, Aabb::from_center_size({}, {2.5, 2.5, 2.5})), 1));
    check_intersection(a, b, rng, tally);
    if (::testing::Test::HasFailure()) break;
  }
  report(tally);
}

// Near-touching, coplanar-face, shared-edge and nearly identical pairs: what breaks naive clippers.
ConvexPolytope adversarial_partner(Rng& rng, const ConvexPolytope& a, const Pose& X_box, const Vec3& size, int kind) {
  const Mat3& R = X_box.R;
  const double gaps[] = {0, 1e-13, -1e-13, 0.3 * kTol, 0.6 * kTol, 2 * kTol, -1e-7, 1e-6};
  const double gap = gaps[static_cast<int>(uniform(rng, 0, 7.999))];
  switch (kind) {
    case 0: {  // face to face, same orientation, offset across the face
      const int axis = static_cast<int>(uniform(rng, 0, 2.999));
      const Vec3 size2{uniform(rng, 0.2, 1.5), uniform(rng, 0.2, 1.5), uniform(rng, 0.2, 1.5)};
      Vec3 offset{uniform(rng, -0.5, 0.5) * size.x, uniform(rng, -0.5, 0.5) * size.y, uniform(rng, -0.5, 0.5) * size.z};
      offset[axis] = 0.5 * (size[axis] + size2[axis]) + gap;
      return ConvexPolytope::box(Pose{R, X_box * offset}, size2);
    }
    case 1: {  // overlapping, sharing two or four face planes
      Vec3 size2 = size;
      size2.x *= uniform(rng, 0.3, 1.5);
      return ConvexPolytope::box(Pose{R, X_box * Vec3{uniform(rng, -0.5, 0.5) * size.x, 0, 0}}, size2);
    }
    case 2: {  // rotated about one of a's edges
      const Vec3 edge_point = X_box * Vec3{0.5 * size.x, 0.5 * size.y, 0};
      const Vec3 axis = R.column(2);
      const Pose turn = Pose::translation(edge_point) * Pose{Mat3::from_axis_angle(axis, uniform(rng, 0, 2 * std::numbers::pi)), {}} *
                        Pose::translation(-edge_point);
      return a.transformed(turn);
    }
    case 3: {  // a nearly identical copy
      const double angle = std::pow(10.0, uniform(rng, -12, -6));
      const Vec3 c = a.centroid();
      const Pose turn = Pose::translation(c + std::pow(10.0, uniform(rng, -13, -7)) * testing::uniform_on_sphere(rng)) *
                        Pose{Mat3::from_axis_angle(testing::uniform_on_sphere(rng), angle), {}} * Pose::translation(-c);
      return a.transformed(turn);
    }
    case 4: {  // nested (scaled copy), or identical
      const double s = uniform(rng, 0, 1) < 0.3 ? 1.0 : uniform(rng, 0.2, 0.99);
      std::vector<Vec3> pts;
      const Vec3 c = a.centroid();
      for (const Vec3& v : a.vertices()) pts.push_back(c + s * (v - c));
      return testing::hull_of(pts);
    }
    case 5: {  // a tetrahedron with its apex on one of a's faces, pointing in or out
      const int f = static_cast<int>(uniform(rng, 0, a.face_count() - 0.001));
      const auto idx = a.face(f);
      const auto v = a.vertices();
      const Vec3 apex = (v[idx[0]] + v[idx[1]] + v[idx[2]]) / 3.0 + gap * a.plane(f).normal;
      const double dir = uniform(rng, 0, 1) < 0.5 ? 1 : -1;
      std::vector<Vec3> pts{apex};
      for (int k = 0; k < 3; ++k) pts.push_back(apex + dir * 0.5 * a.plane(f).normal + 0.3 * testing::uniform_on_sphere(rng));
      return testing::hull_of(pts);
    }
    default: {  // a hull of points, some of them projected onto a's face planes
      std::vector<Vec3> pts = testing::sphere_cloud(rng, 60, a.centroid() + 0.5 * norm(size) * testing::uniform_on_sphere(rng), 0.5 * norm(size));
      for (Vec3& p : pts) {
        if (uniform(rng, 0, 1) < 0.5) {
          const Plane& pl = a.plane(static_cast<int>(uniform(rng, 0, a.face_count() - 0.001)));
          p -= (pl.signed_distance(p) - gap) * pl.normal;
        }
      }
      return testing::hull_of(pts);
    }
  }
}

TEST(Intersect, AdversarialPairsAgainstOracles) {
  auto rng = testing::test_rng();
  Tally tally;
  for (int i = 0; i < testing::property_cases(1400); ++i) {
    const int kind = i % 7;
    const Vec3 size{uniform(rng, 0.2, 1.5), uniform(rng, 0.2, 1.5), uniform(rng, 0.2, 1.5)};
    const Pose X{testing::random_rotation(rng), testing::uniform_in_box(rng, Aabb::from_center_size({}, {6, 6, 6}))};
    // Mostly boxes (exactly coplanar structure); sometimes a hull in the box's place.
    const auto a = kind >= 4 && i % 2 ? testing::random_polytope(rng, X.t, norm(size), testing::Shape::sphere_hull)
                                      : ConvexPolytope::box(X, size);
    const auto b = adversarial_partner(rng, a, X, size, kind);
    check_intersection(a, b, rng, tally);
    check_intersection(b, a, rng, tally);
    if (::testing::Test::HasFailure()) {
      std::printf("failed at case %d (kind %d)\n", i, kind);
      break;
    }
  }
  report(tally);
}

// intersect() answers "empty" before any cut when a plane of the other polytope has every vertex
// of the clipped one beyond it by 2 tolerances. Oracle: the plane-by-plane clip (clip() per plane,
// no such shortcut) must agree on emptiness for gaps on both sides of that margin, including the
// tolerance bands where touching polytopes give a sliver; the full oracle check runs as well.
TEST(Intersect, FaceSeparatedPairsAnswerAsThePlaneByPlaneClip) {
  auto rng = testing::test_rng();
  PolytopeClipper clipper, oracle;
  Tally tally;
  const double gaps[] = {-kTol, 0, 0.25 * kTol, 0.5 * kTol, kTol, 1.5 * kTol, 2 * kTol, 2 * kTol + 1e-12, 2 * kTol + 2e-12,
                         3 * kTol, 1e-6, 0.05};
  for (int i = 0; i < testing::property_cases(400); ++i) {
    const auto first = testing::random_polytope(rng, {}, uniform(rng, 0.2, 2));
    const auto second = testing::random_polytope(rng, {}, uniform(rng, 0.2, 2));
    // Put `loose`'s vertex nearest to one of `fixed`'s faces at the gap above the face's centre
    // (small gaps touch: a sliver; larger ones are apart).
    const ConvexPolytope& fixed = i % 2 == 0 ? first : second;
    const ConvexPolytope& loose = i % 2 == 0 ? second : first;
    const int face = static_cast<int>(rng() % fixed.face_count());
    const Plane pl = fixed.plane(face);
    Vec3 centre{};
    for (const int v : fixed.face(face)) centre = centre + fixed.vertices()[v];
    centre = (1.0 / static_cast<double>(fixed.face(face).size())) * centre;
    Vec3 nearest = loose.vertices()[0];
    for (const Vec3& v : loose.vertices())
      if (pl.signed_distance(v) < pl.signed_distance(nearest)) nearest = v;
    const double gap = gaps[i % std::size(gaps)];
    const ConvexPolytope moved = testing::translated(loose, centre + gap * pl.normal - nearest);
    // Both argument orders (intersect() clips the one with the smaller box, so either may be the clipped).
    const ConvexPolytope& p = i % 4 < 2 ? moved : fixed;
    const ConvexPolytope& q = i % 4 < 2 ? fixed : moved;

    ConvexPolytope out;
    const bool nonempty = clipper.intersect(p, q, out);
    // The same choice of the clipped polytope as intersect().
    const bool clip_p = clips_first(p, q);
    ConvexPolytope expected = clip_p ? p : q;
    const ConvexPolytope& by = clip_p ? q : p;
    bool expected_nonempty = true;
    for (const Plane& plane : by.planes()) {
      if (!oracle.clip(expected, plane)) {
        expected_nonempty = false;
        break;
      }
    }
    ASSERT_EQ(nonempty, expected_nonempty) << "case " << i << ", gap " << gap;
    if (nonempty) {
      EXPECT_EQ(out.vertices().size(), expected.vertices().size()) << "case " << i;
    }
    check_intersection(p, q, rng, tally);
    if (::testing::Test::HasFailure()) break;
  }
  report(tally);
  EXPECT_GT(tally.empty, tally.cases / 4);
}

// intersect_unless: every box it asks about holds a ∩ b (the oracle: sample points inside both,
// uniform in the boxes' overlap and on both surfaces), a predicate that never settles gives the
// plain intersect's result bit for bit, and one that settles at its k-th question stops there.
TEST(Intersect, UnlessAsksOnlyBoxesHoldingTheIntersection) {
  auto rng = testing::test_rng();
  PolytopeClipper plain, early;
  ConvexPolytope exact, out;
  int asked = 0, settled = 0;
  for (int i = 0; i < testing::property_cases(300); ++i) {
    const auto a = testing::hull_of(testing::sphere_cloud(rng, 100, {}, 1));
    const auto b = testing::hull_of(testing::sphere_cloud(rng, 100, testing::uniform_in_box(rng, Aabb::from_center_size({}, {2.5, 2.5, 2.5})), 1));
    const bool hit = plain.intersect(a, b, exact);
    std::vector<Aabb> boxes;
    const auto never = [&](const Aabb& box) {
      boxes.push_back(box);
      return false;
    };
    const auto outcome = early.intersect_unless(a, b, out, never);
    ASSERT_EQ(outcome, hit ? PolytopeClipper::Outcome::intersected : PolytopeClipper::Outcome::empty) << "case " << i;
    if (!hit) continue;
    ASSERT_EQ(out.vertices().size(), exact.vertices().size()) << "case " << i;
    for (size_t v = 0; v < out.vertices().size(); ++v) ASSERT_EQ(out.vertices()[v], exact.vertices()[v]) << "case " << i;
    std::vector<Vec3> inside;
    const Aabb region = a.bounds().intersection(b.bounds());
    for (int k = 0; k < 2000; ++k) inside.push_back(testing::uniform_in_box(rng, region));
    for (const Vec3& p : testing::surface_samples(rng, a, 300)) inside.push_back(p);
    for (const Vec3& p : testing::surface_samples(rng, b, 300)) inside.push_back(p);
    std::erase_if(inside, [&](const Vec3& p) { return !(a.contains(p, 0) && b.contains(p, 0)); });
    asked += static_cast<int>(boxes.size());
    for (const Aabb& box : boxes)
      for (const Vec3& p : inside) ASSERT_TRUE(box.contains(p)) << "case " << i;
    if (boxes.empty()) continue;
    // Settling at a chosen question: it stops there, asked exactly that many times.
    const int k = 1 + static_cast<int>(uniform(rng, 0, boxes.size() - 0.001));
    int questions = 0;
    const auto at_k = [&](const Aabb&) { return ++questions == k; };
    ASSERT_EQ(early.intersect_unless(a, b, out, at_k), PolytopeClipper::Outcome::settled) << "case " << i;
    EXPECT_EQ(questions, k);
    ++settled;
  }
  EXPECT_GT(asked, testing::property_cases(300));
  EXPECT_GT(settled, 0);
}

TEST(Intersect, ChainedClipsStayValid) {
  // Fusion intersects one object with several sensors' hulls in turn.
  auto rng = testing::test_rng();
  PolytopeClipper clipper;
  for (int i = 0; i < testing::property_cases(300); ++i) {
    ConvexPolytope acc = testing::random_polytope(rng, {}, 2, testing::Shape::sphere_hull);
    ConvexPolytope next;
    for (int k = 0; k < 5 && !acc.empty(); ++k) {
      const auto other = testing::random_polytope(rng, 0.4 * testing::uniform_on_sphere(rng), 2);
      const bool hit = clipper.intersect(acc, other, next);
      if (hit) {
        ASSERT_EQ(next.validate(4 * (k + 1) * kTol), "");
        const Vec3 c = next.centroid();
        EXPECT_LE(other.max_plane_distance(c), 1.5 * kTol);
      }
      std::swap(acc, next);
    }
  }
}

TEST(Intersect, NoAllocationAfterWarmUp) {
  auto rng = testing::test_rng();
  std::vector<std::pair<ConvexPolytope, ConvexPolytope>> pairs;
  for (int i = 0; i < 50; ++i) {
    pairs.emplace_back(testing::random_polytope(rng, {}, 1.5),
                       testing::random_polytope(rng, testing::uniform_in_box(rng, Aabb::from_center_size({}, {1, 1, 1})), 1.5));
  }
  PolytopeClipper clipper;
  ConvexPolytope out;
  for (int round = 0; round < 2; ++round) {
    for (const auto& [a, b] : pairs) clipper.intersect(a, b, out);
  }
  const auto before = testing::allocation_count();
  int hits = 0;
  for (const auto& [a, b] : pairs) hits += clipper.intersect(a, b, out);
  EXPECT_EQ(testing::allocation_count(), before);
  EXPECT_GT(hits, 10);
}

}  // namespace
}  // namespace cellwatch
