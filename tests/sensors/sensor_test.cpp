#include "sensors/sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sensors/look_at.h"
#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::error_of;
using testing::uniform;

double degrees(double rad) { return rad * 180 / std::numbers::pi; }
double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }

Sensor::Config basic_config(DepthKind kind = DepthKind::planar) {
  Sensor::Config c;
  c.name = "cam0";
  c.width = 160;
  c.height = 120;
  c.intrinsics = Intrinsics::from_fov(160, 120, 40);
  c.depth_kind = kind;
  c.min_range = 0.2;
  c.max_range = 7.5;
  return c;
}

TEST(Intrinsics, FromFovMakesFootprintsTileTheAperture) {
  const Intrinsics k = Intrinsics::from_fov(160, 120, 40, 30);
  EXPECT_DOUBLE_EQ(k.cx, 79.5);
  EXPECT_DOUBLE_EQ(k.cy, 59.5);
  Sensor::Config c = basic_config();
  c.intrinsics = k;
  const Sensor s(c);
  // The outer footprint edges (image coordinates -0.5 and width-0.5) span exactly the aperture.
  EXPECT_NEAR(degrees(angle_between(s.ray_S(-0.5, 59.5), s.ray_S(159.5, 59.5))), 40, 1e-9);
  EXPECT_NEAR(degrees(angle_between(s.ray_S(79.5, -0.5), s.ray_S(79.5, 119.5))), 30, 1e-9);
  // Square-pixel variant: fy == fx.
  const Intrinsics sq = Intrinsics::from_fov(160, 120, 40);
  EXPECT_NEAR(sq.fy, sq.fx, 1e-9);
  EXPECT_NEAR(sq.fx, 80 / std::tan(20 * std::numbers::pi / 180), 1e-9);
}

TEST(Intrinsics, FromFovRejectsBadAngles) {
  EXPECT_EQ(error_of([] { Intrinsics::from_fov(160, 120, 180, 30); }),
            "horizontal field of view must be in (0, 180) degrees, got 180");
  EXPECT_EQ(error_of([] { Intrinsics::from_fov(160, 120, 40, -1); }),
            "vertical field of view must be in (0, 180) degrees, got -1");
}

TEST(Sensor, RayGridsAreUnitAndMatchTheModel) {
  auto rng = testing::test_rng();
  for (DepthKind kind : {DepthKind::radial, DepthKind::planar}) {
    const Sensor s = testing::random_sensor(rng, kind, 23, 17);
    const RayGrid& c = s.center_rays();
    const RayGrid& k = s.corner_rays();
    ASSERT_EQ(c.size(), 23u * 17u);
    ASSERT_EQ(k.size(), 24u * 18u);
    for (int v = 0; v < 17; ++v)
      for (int u = 0; u < 23; ++u) {
        const Vec3 d = s.ray_S(u, v);
        EXPECT_NEAR(norm(c.direction_S(u, v) - d), 0, 1e-6);
        EXPECT_NEAR(norm(c.direction_W(u, v) - s.X_WS().rotate(d)), 0, 1e-6);
        EXPECT_NEAR(c.range_factor[c.index(u, v)], kind == DepthKind::radial ? 1.0 : 1.0 / d.z, 1e-6);
      }
    for (int j = 0; j < 18; ++j)
      for (int i = 0; i < 24; ++i) {
        EXPECT_NEAR(norm(k.direction_S(i, j) - s.ray_S(i - 0.5, j - 0.5)), 0, 1e-6);
        EXPECT_NEAR(norm(k.direction_W(i, j)), 1, 1e-6);
      }
  }
}

TEST(Sensor, PixelRayPixelRoundTrip) {
  auto rng = testing::test_rng();
  const int n = testing::property_cases(2000);
  for (int i = 0; i < n; ++i) {
    const DepthKind kind = i % 2 ? DepthKind::radial : DepthKind::planar;
    const Sensor s = testing::random_sensor(rng, kind, 64, 48, testing::uniform_vec3(rng, -2, 2));
    const double u = uniform(rng, -0.5, 63.5), v = uniform(rng, -0.5, 47.5);
    const double depth = uniform(rng, s.min_range(), s.max_range());
    const Vec3 p = s.point_W(u, v, depth);
    double u2, v2, d2;
    ASSERT_TRUE(s.project(p, u2, v2, d2));
    EXPECT_NEAR(u2, u, 1e-8);
    EXPECT_NEAR(v2, v, 1e-8);
    EXPECT_NEAR(d2, depth, 1e-9);
    // The depth convention itself: radial = distance, planar = z in the sensor frame.
    const Vec3 p_S = s.X_SW() * p;
    EXPECT_NEAR(kind == DepthKind::radial ? norm(p_S) : p_S.z, depth, 1e-9);
    EXPECT_NEAR(norm(p - s.origin_W()), depth * s.range_factor(u, v), 1e-9);
    EXPECT_TRUE(s.sees(p));
  }
}

TEST(Sensor, APooledPixelsFootprintIsItsBlocksFootprints) {
  // A point seen in pixel (x, y) of the camera is seen in pooled pixel (x / k, y / k), at the same
  // depth: the pooled footprints tile the aperture in blocks (what min-pooling's superset needs).
  auto rng = testing::test_rng();
  const int n = testing::property_cases(2000);
  for (int i = 0; i < n; ++i) {
    const DepthKind kind = i % 2 ? DepthKind::radial : DepthKind::planar;
    const int k = 1 + i % 4;
    const Sensor s = testing::random_sensor(rng, kind, 48, 24, testing::uniform_vec3(rng, -2, 2));
    const Sensor p = s.pooled(k);
    ASSERT_EQ(p.width() * k, s.width());
    ASSERT_EQ(p.height() * k, s.height());
    const double u = uniform(rng, -0.5, 47.5), v = uniform(rng, -0.5, 23.5);
    const Vec3 x = s.point_W(u, v, uniform(rng, s.min_range(), s.max_range()));
    double u1, v1, d1, u2, v2, d2;
    ASSERT_TRUE(s.project(x, u1, v1, d1));
    ASSERT_TRUE(p.project(x, u2, v2, d2));
    EXPECT_NEAR(d2, d1, 1e-9);
    EXPECT_NEAR(u2, (u1 + 0.5) / k - 0.5, 1e-8);  // image coordinates scale about the aperture's corner
    EXPECT_NEAR(v2, (v1 + 0.5) / k - 0.5, 1e-8);
    const double fu = std::floor(u1 + 0.5), fv = std::floor(v1 + 0.5);  // the pixel (x, y)
    if (std::fabs(u1 + 0.5 - fu) > 1e-6 && std::fabs(v1 + 0.5 - fv) > 1e-6) {
      EXPECT_EQ(std::floor(u2 + 0.5), std::floor(fu / k));
      EXPECT_EQ(std::floor(v2 + 0.5), std::floor(fv / k));
    }
    EXPECT_EQ(p.sees(x), s.sees(x));
  }
  EXPECT_EQ(Sensor(basic_config()).pooled(1).intrinsics(), Sensor(basic_config()).intrinsics());
  EXPECT_EQ(error_of([] { (void)Sensor(basic_config()).pooled(3); }),
            "sensor 'cam0': pool 3 must be >= 1 and divide the resolution 160 x 120");
  EXPECT_EQ(error_of([] { (void)Sensor(basic_config()).pooled(0); }),
            "sensor 'cam0': pool 0 must be >= 1 and divide the resolution 160 x 120");
}

TEST(Sensor, ProjectRejectsPointsBehindTheSensorPlane) {
  const Sensor s(basic_config());
  double u, v, d;
  EXPECT_FALSE(s.project({0, 0, -1}, u, v, d));
  EXPECT_FALSE(s.project({1, 0, 0}, u, v, d));
  EXPECT_TRUE(s.project({0, 0, 1}, u, v, d));
  EXPECT_DOUBLE_EQ(u, 79.5);
  EXPECT_DOUBLE_EQ(v, 59.5);
  // +x right, +y down.
  ASSERT_TRUE(s.project({0.1, 0.2, 1}, u, v, d));
  EXPECT_GT(u, 79.5);
  EXPECT_GT(v, 59.5);
}

// The frustum is a valid polytope, and a point projects into the aperture within range exactly
// when the frustum contains it (planar), or only if it does (radial: frustum is a superset).
TEST(Sensor, FrustumMatchesVisibility) {
  auto rng = testing::test_rng();
  const int n = testing::property_cases(200);
  int inside_planar = 0, outside_planar = 0, superset_only = 0;
  for (int i = 0; i < n; ++i) {
    const DepthKind kind = i % 2 ? DepthKind::radial : DepthKind::planar;
    const Sensor s = testing::random_sensor(rng, kind, 40, 30, testing::uniform_vec3(rng, -2, 2));
    const ConvexPolytope& f = s.frustum();
    ASSERT_EQ(f.validate(1e-9), "");
    ASSERT_EQ(f.face_count(), 6);
    const Aabb box = f.bounds().inflated(0.5);
    for (int k = 0; k < 500; ++k) {
      const Vec3 p{uniform(rng, box.min.x, box.max.x), uniform(rng, box.min.y, box.max.y),
                   uniform(rng, box.min.z, box.max.z)};
      const double margin = f.max_plane_distance(p);
      const bool sees = s.sees(p);
      if (sees) {
        EXPECT_LE(margin, 1e-9) << "visible point outside the frustum";
      }
      if (kind == DepthKind::planar && std::fabs(margin) > 1e-9) {
        EXPECT_EQ(sees, margin < 0);
        (sees ? inside_planar : outside_planar)++;
      }
      if (kind == DepthKind::radial && !sees && margin < -1e-9) ++superset_only;
    }
    // Radial tightness: the caps touch the true volume (a corner ray at min_range lies on the
    // near cap; the optical axis at max_range on the far cap).
    if (kind == DepthKind::radial) {
      double min_cos = 1;
      const double xs[2] = {-0.5, 39.5}, ys[2] = {-0.5, 29.5};
      Vec3 tightest;
      for (double x : xs)
        for (double y : ys) {
          const Vec3 d = s.ray_S(x, y);
          if (d.z < min_cos) {
            min_cos = d.z;
            tightest = s.X_WS() * (s.min_range() * d);
          }
        }
      EXPECT_NEAR(f.max_plane_distance(tightest), 0, 1e-9);
      const Vec3 axis_far = s.X_WS() * Vec3{0, 0, s.max_range()};
      EXPECT_NEAR(f.max_plane_distance(axis_far), 0, 1e-9);
    }
  }
  EXPECT_GT(inside_planar, 0);
  EXPECT_GT(outside_planar, 0);
  EXPECT_GT(superset_only, 0);  // the radial superset is strict (range shell corners)
}

TEST(Sensor, MaxRayRange) {
  Sensor::Config c = basic_config(DepthKind::planar);
  const Sensor planar(c);
  EXPECT_NEAR(planar.max_ray_range(), 7.5 / planar.ray_S(-0.5, -0.5).z, 1e-9);
  c.depth_kind = DepthKind::radial;
  EXPECT_DOUBLE_EQ(Sensor(c).max_ray_range(), 7.5);
}

TEST(Sensor, ValidationErrorsNameTheSensorAndValue) {
  auto err = [](auto mutate) {
    Sensor::Config c = basic_config();
    mutate(c);
    return error_of([&] { Sensor s(c); });
  };
  EXPECT_EQ(err([](Sensor::Config&) {}), "");
  EXPECT_EQ(err([](Sensor::Config& c) { c.width = 0; }),
            "sensor 'cam0': resolution must be 1..16384 pixels per side, got 0 x 120");
  EXPECT_EQ(err([](Sensor::Config& c) { c.height = -4; }),
            "sensor 'cam0': resolution must be 1..16384 pixels per side, got 160 x -4");
  EXPECT_EQ(err([](Sensor::Config& c) { c.width = c.height = 16384; }),
            "sensor 'cam0': 16384 x 16384 = 268435456 pixels is more than a sensor may have (16777216, 4096 x 4096)");
  EXPECT_EQ(err([](Sensor::Config& c) { c.intrinsics.fx = -3; }),
            "sensor 'cam0': focal length fx must be positive, got -3");
  EXPECT_EQ(err([](Sensor::Config& c) { c.intrinsics.fy = 0; }),
            "sensor 'cam0': focal length fy must be positive, got 0");
  EXPECT_EQ(err([](Sensor::Config& c) { c.intrinsics.fx = NAN; }),
            "sensor 'cam0': focal length fx must be positive, got nan");
  EXPECT_EQ(err([](Sensor::Config& c) { c.intrinsics.cy = INFINITY; }),
            "sensor 'cam0': principal point must be finite, got (79.5, inf)");
  EXPECT_EQ(err([](Sensor::Config& c) { c.min_range = 0; }),
            "sensor 'cam0': range must satisfy 0 < min < max (finite), got [0, 7.5]");
  EXPECT_EQ(err([](Sensor::Config& c) { c.max_range = 0.1; }),
            "sensor 'cam0': range must satisfy 0 < min < max (finite), got [0.2, 0.1]");
  EXPECT_EQ(err([](Sensor::Config& c) { c.X_WS.t.y = NAN; }), "sensor 'cam0': pose has a non-finite entry");
  EXPECT_EQ(err([](Sensor::Config& c) { c.X_WS.R.m[0][0] = 1.1; }),
            "sensor 'cam0': pose rotation is not orthonormal (|R^T R - I|, |det R - 1| up to 0.21, allowed 1e-06)");
  EXPECT_EQ(err([](Sensor::Config& c) { c.X_WS.R.m[2][2] = -1; }),  // a reflection
            "sensor 'cam0': pose rotation is not orthonormal (|R^T R - I|, |det R - 1| up to 2, allowed 1e-06)");
  EXPECT_EQ(err([](Sensor::Config& c) { c.name = ""; }), "sensor: empty name");
}

TEST(LookAt, PointsTheOpticalAxisAtTheTargetWithWorldUp) {
  auto rng = testing::test_rng();
  for (int i = 0; i < testing::property_cases(500); ++i) {
    const Vec3 position = testing::uniform_vec3(rng, -3, 3), target = testing::uniform_vec3(rng, -3, 3);
    const Vec3 dir = normalized(target - position);
    if (std::fabs(dir.z) > 0.99) continue;
    const Pose X = look_at(position, target);
    EXPECT_LT(X.R.orthonormality_error(), 1e-12);
    EXPECT_NEAR(norm(X.R.column(2) - dir), 0, 1e-12);
    EXPECT_NEAR(X.R.column(0).z, 0, 1e-12);  // image rows are horizontal
    EXPECT_LT(X.R.column(1).z, 0);           // image down points down in the world
    EXPECT_EQ(X.t, position);
    // The target projects onto the principal point.
    EXPECT_NEAR(norm(X.inverse() * target - Vec3{0, 0, norm(target - position)}), 0, 1e-9);
  }
  // A custom up: looking down the world z axis with image up = +y.
  const Pose down = look_at({0, 0, 3}, {0, 0, 0}, {0, 1, 0});
  EXPECT_NEAR(norm(down.R.column(2) - Vec3{0, 0, -1}), 0, 1e-12);
  EXPECT_NEAR(norm(down.R.column(1) - Vec3{0, -1, 0}), 0, 1e-12);
}

TEST(LookAt, Errors) {
  EXPECT_EQ(error_of([] {
              look_at({0, 0, 3}, {0, 0, 0});
            }),
            "look_at: the view direction is (anti)parallel to up, image up is undefined");
  EXPECT_EQ(error_of([] { look_at({1, 2, 3}, {1, 2, 3}); }), "look_at: target equals position");
  EXPECT_EQ(error_of([] { look_at({0, 0, 0}, {1, 0, 0}, {0, 0, 0}); }), "look_at: up vector is zero");
}

}  // namespace
}  // namespace cellwatch
