#include "sensors/scene_object.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sensors/config_error.h"
#include "sensors/simulated_world.h"
#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::error_of;

TEST(LinearMotion, InterpolatesAndHolds) {
  const LinearMotion m({1, 3, 4}, {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}});
  EXPECT_EQ(m.position(0), (Vec3{0, 0, 0}));  // held before the first waypoint
  EXPECT_EQ(m.position(2), (Vec3{1, 0, 0}));
  EXPECT_EQ(m.position(3.5), (Vec3{2, 1, 0}));
  EXPECT_EQ(m.position(9), (Vec3{2, 2, 0}));  // held after the last
  EXPECT_EQ(m.velocity(2), (Vec3{1, 0, 0}));
  EXPECT_EQ(m.velocity(3.5), (Vec3{0, 2, 0}));
  EXPECT_EQ(m.velocity(0.5), (Vec3{}));
  EXPECT_EQ(m.velocity(5), (Vec3{}));
  EXPECT_DOUBLE_EQ(m.distance(3.5), 3);
  EXPECT_EQ(m.direction(9), (Vec3{0, 1, 0}));
  const LinearMotion walk = LinearMotion::along_path({{0, 0, 0}, {3, 0, 0}, {3, 0, 0}, {3, 4, 0}}, 2, 1);
  EXPECT_EQ(walk.times(), (std::vector<double>{1, 2.5, 4.5}));
  EXPECT_EQ(error_of([] { LinearMotion({0, 0}, {{}, {}}); }), "motion: waypoint times must increase, got 0 after 0");
}

TEST(SceneObject, RigidGroundTruthFollowsTheMotion) {
  const Mat3 R = Mat3::from_rpy(0.3, 0, 0.5);
  const SceneObject o =
      SceneObject::rigid("cart", 4, Shape::box({0.5, 0.5, 1}), R, LinearMotion({0, 4}, {{1, 1, 0.5}, {3, 1, 0.5}}));
  EXPECT_EQ(o.id(), 4);
  EXPECT_TRUE(o.contains({2, 1, 0.5}, 2));
  EXPECT_FALSE(o.contains({2, 1, 0.5}, 0));
  const auto prims = o.primitives(2);
  ASSERT_EQ(prims.size(), 1u);
  EXPECT_EQ(prims[0].shape.type, ShapeType::box);
  EXPECT_EQ(prims[0].X_WP.t, (Vec3{2, 1, 0.5}));
  EXPECT_EQ(prims[0].X_WP.R.m[0][1], R.m[0][1]);
  auto rng = testing::test_rng();
  std::vector<Vec3> pts;
  o.sample_interior(rng, 3000, 2, pts);
  const Aabb b = o.bounds(2);
  Vec3 mean;
  for (const Vec3& p : pts) {
    EXPECT_TRUE(o.contains(p, 2));
    EXPECT_TRUE(b.contains(p));
    mean += p / 3000.0;
  }
  EXPECT_LT(norm(mean - Vec3{2, 1, 0.5}), 0.02);
}

PersonConfig walker() {
  PersonConfig c;
  c.path = {{-1, 2, 0}, {5, 2, 0}};
  c.speed = 1.5;
  c.start = 1;
  return c;
}

TEST(Person, WalksThePathAtItsSpeedWithPlausibleLimbs) {
  const SceneObject p = SceneObject::person("worker", 2, walker());
  ASSERT_EQ(p.part_count(), PersonModel::kPartCount);
  for (int i = 0; i < p.part_count(); ++i) EXPECT_EQ(p.part_shape(i).type, ShapeType::capsule);
  for (double t = 0; t < 6; t += 0.05) {
    const Aabb b = p.bounds(t);
    const double x = t <= 1 ? -1 : std::min(5.0, -1 + 1.5 * (t - 1));
    EXPECT_NEAR(b.center().y, 2, 0.2);
    EXPECT_NEAR(0.5 * (b.min.x + b.max.x), x, 0.35) << t;
    // Exact lowest and highest surface points of the capsules.
    double low = 1e9, high = -1e9;
    for (const PlacedShape& c : p.primitives(t)) {
      for (double end : {-0.5, 0.5}) {
        const double z = (c.X_WP * Vec3{0, 0, end * c.shape.length}).z;
        low = std::min(low, z - c.shape.radius);
        high = std::max(high, z + c.shape.radius);
      }
    }
    EXPECT_LE(high, 1.75 + 1e-9);  // the head reaches the height standing, bobs a little walking
    EXPECT_GT(high, 1.70);
    EXPECT_NEAR(low, 0, 1e-9);  // the lower foot stands on the floor
    EXPECT_LT(b.size().y, 0.7);
    // Pelvis-height point between the hips is inside; a point 1 m ahead is not.
    EXPECT_TRUE(p.contains({x, 2, 1.1}, t));
    EXPECT_FALSE(p.contains({x + 1, 2, 1.1}, t));
  }
  // The legs swing while walking, and stand still before the start.
  EXPECT_NE(p.bounds(2.0).size().x, p.bounds(2.3).size().x);
  EXPECT_EQ(p.bounds(0.0), p.bounds(0.5));
  PersonConfig tall = walker();
  tall.height = 2.0;
  EXPECT_NEAR(SceneObject::person("tall", 0, tall).bounds(0).max.z, 2.0, 1e-9);
  tall.height = 3;
  EXPECT_EQ(error_of([&] { SceneObject::person("x", 0, tall); }), "person: height must be in [0.5, 2.5] m, got 3");
}

// Samples are uniform over the union of the (overlapping) capsules: the share that falls in each
// part matches an independent Monte Carlo estimate from uniform points in the bounding box.
TEST(Person, InteriorSamplesAreUniformOverTheUnion) {
  const SceneObject p = SceneObject::person("worker", 2, walker());
  const double t = 2.2;
  auto rng = testing::test_rng();
  const auto parts = p.primitives(t);
  const int n = testing::property_cases(20000);
  std::vector<Vec3> samples;
  p.sample_interior(rng, n, t, samples);
  const Aabb b = p.bounds(t);
  std::vector<int> in_part_samples(parts.size()), in_part_box(parts.size());
  int in_union_box = 0;
  for (const Vec3& s : samples)
    for (size_t i = 0; i < parts.size(); ++i) in_part_samples[i] += parts[i].contains(s) ? 1 : 0;
  const int m = 20 * n;
  for (int k = 0; k < m; ++k) {
    const Vec3 q{testing::uniform(rng, b.min.x, b.max.x), testing::uniform(rng, b.min.y, b.max.y),
                 testing::uniform(rng, b.min.z, b.max.z)};
    if (!p.contains(q, t)) continue;
    ++in_union_box;
    for (size_t i = 0; i < parts.size(); ++i) in_part_box[i] += parts[i].contains(q) ? 1 : 0;
  }
  for (size_t i = 0; i < parts.size(); ++i) {
    const double expected = double(in_part_box[i]) / in_union_box;
    const double got = double(in_part_samples[i]) / n;
    EXPECT_NEAR(got, expected, 5 * std::sqrt(expected * (1 - expected) / n) + 0.005) << "part " << i;
  }
}

// Every rendered pixel lies on the surface of the object whose id it carries.
TEST(SimulatedWorld, RenderedPointsLieOnTheGroundTruthSurface) {
  std::vector<SceneObject> objects;
  objects.push_back(
      SceneObject::rigid("table", 0, Shape::box({1.2, 0.8, 0.05}), Mat3{}, LinearMotion(Vec3{0, 0, 0.75})));
  objects.push_back(SceneObject::rigid("ball", 1, Shape::sphere(0.15), Mat3{},
                                       LinearMotion({0, 2}, {{-0.5, -0.5, 1.0}, {0.5, 0.5, 1.0}})));
  objects.push_back(SceneObject::person("worker", 2, walker()));
  SimulatedWorld world(std::move(objects));
  EXPECT_EQ(world.first_free_id(), 3);
  int updates = 0;
  const int extra = world.scene().add_box({0.2, 0.2, 0.2}, 3);
  world.add_updater([&](double t, RaycastScene& scene) {
    ++updates;
    scene.set_pose(extra, Pose::translation({0, 0, 2.0 + t}));
  });
  auto rng = testing::test_rng();
  DepthImage depth;
  IdImage ids;
  for (double t : {0.0, 1.0, 2.5}) {
    world.set_time(t);
    for (DepthKind kind : {DepthKind::radial, DepthKind::planar}) {
      const Sensor s = testing::random_sensor(rng, kind, 48, 36, {0.5, 1, 0.8});
      ASSERT_TRUE(world.render(s, depth, ids));
      int seen = 0;
      for (int v = 0; v < 36; ++v)
        for (int u = 0; u < 48; ++u) {
          if (std::isnan(depth.at(u, v))) continue;
          ++seen;
          const Vec3 p = s.point_W(u, v, depth.at(u, v));
          const int id = ids.at(u, v);
          if (id == 3) {
            EXPECT_NEAR(Shape::box({0.2, 0.2, 0.2}).signed_distance(p - Vec3{0, 0, 2.0 + t}), 0, 1e-4);
            continue;
          }
          ASSERT_GE(id, 0);
          ASSERT_LT(id, 3);
          EXPECT_NEAR(world.objects()[static_cast<size_t>(id)].signed_distance(p, t), 0, 1e-4);
        }
      EXPECT_GT(seen, 0);
    }
  }
  EXPECT_EQ(updates, 3);  // one per set_time after the updater was added
}

}  // namespace
}  // namespace cellwatch
