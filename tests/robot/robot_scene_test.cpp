// The robot's virtual depth images against brute-force ray casting of its collision geometry, and
// instance updates against scenes rebuilt from scratch.
#include "robot/robot_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "robot/model_library.h"
#include "sensors/look_at.h"
#include "tests/robot/robot_test_util.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Sensor make_sensor(int width, int height, DepthKind kind, const Vec3& position, const Vec3& target) {
  Sensor::Config c;
  c.name = "cam";
  c.width = width;
  c.height = height;
  c.intrinsics = Intrinsics::from_fov(width, height, 60);
  c.depth_kind = kind;
  c.min_range = 0.2;
  c.max_range = 7.5;
  c.X_WS = look_at(position, target);
  return Sensor(c);
}

// Nearest hit along o + t d (t > 0) of a triangle grown (grow > 0) or shrunk (grow < 0) by `grow`
// in barycentric coordinates (Möller-Trumbore, double precision).
double ray_triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c, double grow) {
  const Vec3 e1 = b - a, e2 = c - a, p = cross(d, e2);
  const double det = dot(e1, p);
  if (std::abs(det) < 1e-300) return kInf;
  const Vec3 s = o - a;
  const double u = dot(s, p) / det;
  const Vec3 qv = cross(s, e1);
  const double v = dot(d, qv) / det;
  if (u < -grow || v < -grow || u + v > 1 + grow) return kInf;
  const double t = dot(e2, qv) / det;
  return t > 0 ? t : kInf;
}

// Slab test against the box [-h, h] (h grown by `grow`), ray in the box frame.
double ray_box(const Vec3& o, const Vec3& d, const Vec3& half, double grow) {
  double t0 = 0, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    const double h = half[k] + grow;
    if (std::abs(d[k]) < 1e-300) {
      if (std::abs(o[k]) > h) return kInf;
      continue;
    }
    double a = (-h - o[k]) / d[k], b = (h - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 && t0 > 0 ? t0 : kInf;
}

struct Hit {
  double t = kInf;
  int link = kNoId;
  double other_t = kInf;  // nearest hit of any other link (coplanar faces of two links tie)
};

// Brute force over every shape of every link at link poses X_WL (meshes and boxes only: the builtins).
Hit cast(const RobotModel& m, const std::vector<Pose>& X_WL, const Vec3& o_W, const Vec3& d_W, double grow) {
  Hit best;
  for (const int l : m.geometry_links()) {
    for (const CollisionShape& s : m.link(l).shapes) {
      const Pose X_SW = (X_WL[l] * s.X_LS).inverse();
      const Vec3 o = X_SW * o_W, d = X_SW.rotate(d_W);
      double t = kInf;
      if (s.shape.type == ShapeType::box) {
        t = ray_box(o, d, 0.5 * s.shape.size, grow);
      } else {
        const TriangleMesh& mesh = *s.shape.mesh;
        const Aabb b = s.shape.bounds().inflated(1e-6);
        if (ray_box(o - b.center(), d, 0.5 * b.size(), 0) == kInf && !b.contains(o)) continue;
        for (const auto& tri : mesh.triangles)
          t = std::min(t, ray_triangle(o, d, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]], grow));
      }
      if (t < best.t) {
        if (best.link != l) best.other_t = best.t;
        best.t = t;
        best.link = l;
      } else if (l != best.link) {
        best.other_t = std::min(best.other_t, t);
      }
    }
  }
  return best;
}

// Every pixel whose brute-force result does not depend on a hair's width at silhouettes must match:
// same link id, same depth (float rendering: 1e-4 m), including the range and pull rules.
void check_against_brute_force(const RobotModel& m, const std::vector<double>& q, const Pose& X_WB, const Sensor& sensor,
                               double pull) {
  RobotScene scene(m, X_WB);
  ASSERT_TRUE(scene.set_configuration(q));
  DepthImage depth;
  IdImage ids;
  ASSERT_TRUE(scene.render(sensor, depth, ids, pull));
  ASSERT_EQ(depth.width, sensor.width());
  const auto X_WL = m.link_poses(q, X_WB);
  int hits = 0, ambiguous = 0, checked = 0;
  for (int v = 0; v < sensor.height(); ++v) {
    for (int u = 0; u < sensor.width(); ++u) {
      const Vec3 d_W = sensor.X_WS().rotate(sensor.ray_S(u, v));
      const Hit wide = cast(m, X_WL, sensor.origin_W(), d_W, 1e-6), narrow = cast(m, X_WL, sensor.origin_W(), d_W, -1e-6);
      if (wide.link != narrow.link || std::abs(wide.t - narrow.t) > 1e-5 || wide.other_t - wide.t < 1e-5) {
        ++ambiguous;
        continue;
      }
      const double factor = sensor.range_factor(u, v);
      const double range_depth = wide.t / factor;  // depth in the sensor's convention
      const bool valid = wide.link != kNoId && sensor.in_range(range_depth);
      const float got = depth.at(u, v);
      ++checked;
      if (!valid) {
        ASSERT_TRUE(std::isnan(got)) << "pixel " << u << "," << v << " expected invalid, got " << got;
        ASSERT_EQ(ids.at(u, v), kNoId);
        continue;
      }
      ++hits;
      const double want = std::max(0.0, wide.t - pull) / factor;
      ASSERT_EQ(ids.at(u, v), wide.link) << "pixel " << u << "," << v;
      ASSERT_NEAR(got, want, 1e-4) << "pixel " << u << "," << v;
    }
  }
  EXPECT_GT(hits, sensor.pixel_count() / 50) << "the robot should fill part of the image";
  EXPECT_LT(ambiguous, sensor.pixel_count() / 100) << "silhouettes and ties between touching links only";
  EXPECT_EQ(checked + ambiguous, sensor.pixel_count());
}

TEST(RobotScene, Rx160MeshesMatchBruteForceRayCasting) {
  const RobotModel m = load_builtin_robot("rx160");
  auto rng = testing::test_rng();
  const Sensor radial = make_sensor(64, 48, DepthKind::radial, {3.0, -2.0, 1.8}, {0.3, 0, 1.0});
  const Sensor planar = make_sensor(64, 48, DepthKind::planar, {-1.5, 2.5, 2.5}, {0.2, 0, 1.0});
  check_against_brute_force(m, std::vector<double>(6, 0.0), Pose::identity(), radial, 0);
  for (int c = 0; c < testing::property_cases(4); ++c) {
    const auto q = testing::random_q(m, rng);
    check_against_brute_force(m, q, Pose::identity(), c % 2 ? planar : radial, c % 2 ? 0.05 : 0);
  }
}

TEST(RobotScene, Rx130BoxesMatchBruteForceRayCasting) {
  const RobotModel m = load_builtin_robot("rx130");
  auto rng = testing::test_rng();
  const Pose X_WB = Pose::from_rpy({2, 2, 0}, {0, 0, 0.3});
  const Sensor sensor = make_sensor(80, 60, DepthKind::radial, {4.5, 0.5, 2.5}, {2, 2, 1});
  for (int c = 0; c < testing::property_cases(10); ++c)
    check_against_brute_force(m, testing::random_q(m, rng), X_WB, sensor, c % 2 ? 0.05 : 0);
}

bool same_images(const DepthImage& a, const DepthImage& b, const IdImage& ia, const IdImage& ib) {
  if (a.width != b.width || a.height != b.height) return false;
  for (size_t k = 0; k < a.size(); ++k) {
    const bool na = std::isnan(a.pixels[k]), nb = std::isnan(b.pixels[k]);
    if (na != nb || (!na && a.pixels[k] != b.pixels[k]) || ia.pixels[k] != ib.pixels[k]) return false;
  }
  return true;
}

TEST(RobotScene, InstanceUpdatesEqualScenesBuiltAtTheConfiguration) {
  auto rng = testing::test_rng();
  for (const char* name : {"ur5e", "rx130"}) {
    const RobotModel m = load_builtin_robot(name);
    const Pose X_WB = Pose::from_rpy({0.2, -0.1, 0.5}, {0, 0, 1});
    const Sensor sensor = make_sensor(160, 120, DepthKind::planar, {2.5, 1.5, 2.0}, {0, 0, 0.8});
    RobotScene moving(m, X_WB);
    DepthImage d1, d2;
    IdImage i1, i2;
    for (int c = 0; c < testing::property_cases(20); ++c) {
      const auto q = testing::random_q(m, rng);
      ASSERT_TRUE(moving.set_configuration(q));
      RobotScene fresh(m, X_WB);
      ASSERT_TRUE(fresh.set_configuration(q));
      ASSERT_TRUE(moving.render(sensor, d1, i1, 0.02));
      ASSERT_TRUE(fresh.render(sensor, d2, i2, 0.02));
      EXPECT_TRUE(same_images(d1, d2, i1, i2)) << name << " configuration " << c;
    }
  }
}

TEST(RobotScene, RejectsBadConfigurationsAndRendersNothingBeforeTheFirst) {
  const RobotModel m = load_builtin_robot("rx130");
  RobotScene scene(m);
  const Sensor sensor = make_sensor(32, 24, DepthKind::radial, {3, 0, 1}, {0, 0, 1});
  DepthImage depth;
  IdImage ids;
  EXPECT_FALSE(scene.render(sensor, depth, ids));
  EXPECT_EQ(depth.width, 32);
  EXPECT_TRUE(std::isnan(depth.at(16, 12)));
  EXPECT_FALSE(scene.set_configuration(std::vector<double>{0, 0, 0}));
  EXPECT_FALSE(scene.set_configuration(std::vector<double>{0, 0, std::nan(""), 0, 0, 0}));
  EXPECT_TRUE(scene.set_configuration(std::vector<double>(6, 0.0)));
  EXPECT_TRUE(scene.render(sensor, depth, ids));
  EXPECT_FALSE(std::isnan(depth.at(16, 12)));  // the upright arm at the image centre
}

TEST(RobotScene, PartsInASharedSceneCarryOffsetIds) {
  const RobotModel m = load_builtin_robot("rx130");
  RaycastScene scene;
  const int wall = scene.add_box({0.1, 4, 3}, 0);
  ASSERT_TRUE(scene.set_pose(wall, Pose::translation({-1.5, 0, 1.5})));
  RobotParts robot(m, scene, 10);
  EXPECT_EQ(robot.part_count(), 7);
  ASSERT_TRUE(robot.set_configuration(scene, std::vector<double>(6, 0.0), Pose::identity()));
  scene.commit();
  const Sensor sensor = make_sensor(64, 48, DepthKind::radial, {3, 0, 1}, {0, 0, 1});
  DepthImage depth;
  IdImage ids;
  ASSERT_TRUE(scene.render(sensor, depth, ids));
  std::vector<int> count(20, 0);
  for (const int id : ids.pixels)
    if (id != kNoId) ++count[id];
  EXPECT_GT(count[0], 0);  // the wall behind the robot
  for (int id = 1; id < 10; ++id) EXPECT_EQ(count[id], 0);
  int robot_pixels = 0;
  for (int id = 10; id < 20; ++id) {
    robot_pixels += count[id];
    if (count[id] > 0) {
      EXPECT_GE(robot.link_of_id(id), 0);
    }
  }
  EXPECT_GT(robot_pixels, 0);
  EXPECT_EQ(robot.link_of_id(0), -1);
  EXPECT_EQ(robot.link_of_id(10 + m.tool_link()), -1);  // the tool link has no geometry
  EXPECT_EQ(robot.link_of_id(12), 2);
}

}  // namespace
}  // namespace cellwatch
