// Conservative tessellation, link hulls and inflation by a safety margin, checked by sampling and
// against Steiner's formula.
#include "robot/link_geometry.h"

#include <gtest/gtest.h>

#include <numbers>

#include "robot/model_library.h"
#include "tests/robot/robot_test_util.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using std::numbers::pi;

ConvexPolytope hull_of(const Shape& shape) {
  std::vector<Vec3> points;
  append_conservative_points(shape, Pose::identity(), points);
  ConvexPolytope p;
  EXPECT_EQ(convex_hull(points, p), HullStatus::ok);
  return p;
}

TEST(LinkGeometry, BallCoversContainTheUnitBall) {
  for (int level = 0; level <= 3; ++level) {
    const BallCover& c = unit_ball_cover(level);
    EXPECT_EQ(c.vertices.size(), 10u * (1u << (2 * level)) + 2);
    for (const auto& [a, b, d] : c.triangles) {
      const Vec3 n = normalized(cross(c.vertices[b] - c.vertices[a], c.vertices[d] - c.vertices[a]));
      EXPECT_GE(dot(n, c.vertices[a]), 1.0) << "level " << level;  // every face plane outside the ball, facing out
    }
    for (const Vec3& v : c.vertices) EXPECT_NEAR(norm(v), c.circumradius, 1e-12);
  }
  EXPECT_NEAR(unit_ball_cover(1).circumradius, 1.0705, 1e-4);  // see kInflationSubdivisions
  EXPECT_LT(unit_ball_cover(2).circumradius, 1.02);
  EXPECT_NEAR(inflation_excess_bound(0.05), 0.05 * (unit_ball_cover(kInflationSubdivisions).circumradius - 1), 1e-15);
}

TEST(LinkGeometry, ConservativePointsOfPrimitivesContainThePrimitive) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> s(0.05, 1);
  for (int c = 0; c < testing::property_cases(100); ++c) {
    const double r = s(rng), len = s(rng);
    for (const Shape& shape : {Shape::cylinder(r, len), Shape::sphere(r), Shape::capsule(r, len),
                               Shape::box({r, len, 0.5 * (r + len)})}) {
      SCOPED_TRACE(to_string(shape.type));
      const ConvexPolytope hull = hull_of(shape);
      ASSERT_EQ(hull.validate(1e-9), "");
      for (int i = 0; i < 200; ++i) EXPECT_TRUE(hull.contains(testing::random_point_of_shape(shape, rng), 1e-12));
      // Tight: the circumscribed stand-ins exceed the exact volume only a little.
      EXPECT_GE(hull.volume(), shape.volume() * (1 - 1e-12));
      EXPECT_LE(hull.volume(), shape.volume() * (shape.type == ShapeType::cylinder ? 1.01 : 1.06));
    }
  }
}

TEST(LinkGeometry, SteinerVolumeOfABoxIsExact) {
  // box a x b x c grown by s: abc + 2(ab + bc + ca) s + pi (a + b + c) s^2 + 4/3 pi s^3.
  const double a = 0.3, b = 0.5, c = 1.1, s = 0.07;
  const auto box = ConvexPolytope::box(Aabb::from_center_size({1, 2, 3}, {a, b, c}));
  EXPECT_NEAR(ball_sum_volume(box, s),
              a * b * c + 2 * (a * b + b * c + c * a) * s + pi * (a + b + c) * s * s + 4.0 / 3 * pi * s * s * s, 1e-12);
}

// Every point within `margin` of p, sampled as a surface point plus a random offset of length at
// most margin (a third of them exactly margin, the hardest case), must lie inside the inflation;
// and the inflation's volume must lie between vol(p ⊕ B(margin)) and vol(p ⊕ B(margin * R)).
void check_inflation(const ConvexPolytope& p, double margin, std::mt19937_64& rng, int samples) {
  ConvexPolytope out;
  ASSERT_EQ(inflate(p, margin, out), HullStatus::ok);
  ASSERT_EQ(out.validate(1e-9), "");
  const TriangleMesh surface = testing::polytope_mesh(p);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < samples; ++i) {
    const double len = i % 3 == 0 ? margin : margin * std::cbrt(u(rng));
    const Vec3 x = (i % 5 == 0 ? p.vertices()[i % p.vertices().size()] : testing::random_surface_point(surface, rng)) +
                   len * testing::random_unit(rng);
    ASSERT_TRUE(out.contains(x, 1e-9)) << "point " << i << " at " << len << " outside by " << out.max_plane_distance(x);
  }
  const double R = unit_ball_cover(kInflationSubdivisions).circumradius;
  EXPECT_GE(out.volume(), ball_sum_volume(p, margin) * (1 - 1e-9));
  EXPECT_LE(out.volume(), ball_sum_volume(p, margin * R) * (1 + 1e-9));
  // Not absurd: no vertex further than margin * R from p's vertices' hull (here: from p's bounds).
  EXPECT_TRUE(p.bounds().inflated(margin * R + 1e-9).contains(out.bounds().min));
  EXPECT_TRUE(p.bounds().inflated(margin * R + 1e-9).contains(out.bounds().max));
}

TEST(LinkGeometry, InflationContainsTheMinkowskiSumOfRandomPolytopes) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(-0.5, 0.5), m(0.005, 0.2);
  for (int c = 0; c < testing::property_cases(40); ++c) {
    std::vector<Vec3> pts(4 + c % 30);
    for (Vec3& v : pts) v = {u(rng), 0.2 * u(rng), 2 * u(rng)};  // elongated, with sharp corners
    ConvexPolytope p;
    ASSERT_EQ(convex_hull(pts, p), HullStatus::ok);
    check_inflation(p, m(rng), rng, 2000);
  }
}

TEST(LinkGeometry, InflationContainsTheMinkowskiSumOfRealLinks) {
  auto rng = testing::test_rng();
  for (const char* name : {"rx160", "ur5e", "rx130"}) {
    const RobotModel model = load_builtin_robot(name);
    for (const int l : model.geometry_links()) {
      SCOPED_TRACE(std::string(name) + " " + model.link(l).name);
      check_inflation(model.link(l).hull, 0.05, rng, testing::property_cases(3000));
    }
  }
}

TEST(LinkGeometry, SimplifiedHullsStayWithinTheirDeviation) {
  const RobotModel model = load_builtin_robot("ur5e");
  auto rng = testing::test_rng();
  for (const int l : model.geometry_links()) {
    const ConvexPolytope& p = model.link(l).hull;
    SCOPED_TRACE(model.link(l).name);
    ConvexPolytope s;
    double deviation = -1;
    ASSERT_EQ(simplify_hull(p, 0.02, s, deviation), HullStatus::ok);
    EXPECT_GE(deviation, 0);
    EXPECT_LE(deviation, 0.02);
    EXPECT_LT(s.vertices().size(), p.vertices().size());
    for (const Vec3& v : s.vertices()) EXPECT_TRUE(p.contains(v, 1e-9));  // s ⊆ p
    // p ⊆ s ⊕ B(deviation): so inflating s by margin + deviation covers p ⊕ B(margin).
    ConvexPolytope zone;
    ASSERT_EQ(inflate(s, 0.05 + deviation, zone), HullStatus::ok);
    const TriangleMesh surface = testing::polytope_mesh(p);
    for (int i = 0; i < testing::property_cases(2000); ++i) {
      const Vec3 x = testing::random_surface_point(surface, rng) + 0.05 * testing::random_unit(rng);
      ASSERT_TRUE(zone.contains(x, 1e-9)) << "outside by " << zone.max_plane_distance(x);
    }
  }
}

TEST(LinkGeometry, ZeroMarginCopiesAndEmptyStaysEmpty) {
  const auto box = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  ConvexPolytope out;
  EXPECT_EQ(inflate(box, 0, out), HullStatus::ok);
  EXPECT_EQ(out.vertices().size(), 8u);
  EXPECT_EQ(inflate(ConvexPolytope{}, 0.1, out), HullStatus::empty_input);
  EXPECT_TRUE(out.empty());
}

TEST(LinkGeometry, LinkHullContainsEveryShapeInTheLinkFrame) {
  auto rng = testing::test_rng();
  const Pose X1 = Pose::from_rpy({0.1, 0.2, 0.3}, {0.3, -0.2, 1.0});
  const Pose X2 = Pose::from_rpy({-0.4, 0, 0}, {0, 0.5, 0});
  const std::vector<CollisionShape> shapes{{Shape::cylinder(0.1, 0.6), X1, "cylinder"},
                                           {Shape::sphere(0.2), X2, "sphere"},
                                           {Shape::box({0.2, 0.3, 0.4}), Pose::identity(), "box"}};
  ConvexPolytope hull;
  ASSERT_EQ(link_hull(shapes, hull), HullStatus::ok);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const double a = pi * u(rng);
    EXPECT_TRUE(hull.contains(X1 * Vec3{0.1 * std::cos(a), 0.1 * std::sin(a), 0.3 * u(rng)}, 1e-12));
    EXPECT_TRUE(hull.contains(X2 * (0.2 * testing::random_unit(rng)), 1e-12));
    EXPECT_TRUE(hull.contains({0.1 * u(rng), 0.15 * u(rng), 0.2 * u(rng)}, 1e-12));
  }
  EXPECT_EQ(link_hull({}, hull), HullStatus::empty_input);
  EXPECT_TRUE(hull.empty());
}

}  // namespace
}  // namespace cellwatch
