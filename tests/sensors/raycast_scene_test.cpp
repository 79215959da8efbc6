#include "sensors/raycast_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "sensors/shape.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::uniform;

Shape random_shape(std::mt19937_64& rng, int kind) {
  switch (kind % 4) {
    case 0:
      return Shape::sphere(uniform(rng, 0.05, 0.6));
    case 1:
      return Shape::box(testing::uniform_vec3(rng, 0.05, 1.0));
    case 2:
      return Shape::cylinder(uniform(rng, 0.05, 0.5), uniform(rng, 0.05, 1.2));
    default:
      return Shape::capsule(uniform(rng, 0.05, 0.4), uniform(rng, 0.0, 1.0));
  }
}

struct Comparison {
  int compared = 0, hits = 0, skipped = 0;
};

// Compares every pixel of a rendered image with the sphere-tracing oracle. Pixels whose answer is
// ill-conditioned (grazing rays, silhouette edges: origins shifted by 2 micrometres sideways change
// hit/miss or the range by more than 5e-6 m) are skipped and counted.
void compare_with_oracle(const Sensor& s, const std::vector<PlacedShape>& shapes, const std::vector<int>& ids,
                         const DepthImage& depth, const IdImage& id_image, Comparison& c) {
  const Vec3 o = s.origin_W();
  const double t_max = s.max_ray_range() * 1.01;
  for (int v = 0; v < s.height(); ++v) {
    for (int u = 0; u < s.width(); ++u) {
      const Vec3 d = s.X_WS().rotate(s.ray_S(u, v));
      const auto ref = testing::sphere_trace(shapes, o, d, t_max);
      const double factor = s.range_factor(u, v);
      const bool ref_valid = ref.hit && s.in_range(ref.range / factor);
      bool ill = false;
      const Vec3 e1 = normalized(cross(d, std::fabs(d.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
      const Vec3 e2 = cross(d, e1);
      for (const Vec3& shift : {e1, -e1, e2, -e2}) {
        const auto r = testing::sphere_trace(shapes, o + 2e-6 * shift, d, t_max);
        const bool valid = r.hit && s.in_range(r.range / factor);
        if (valid != ref_valid || (valid && std::fabs(r.range - ref.range) > 5e-6)) ill = true;
      }
      // Depths within a micrometre of a range limit can round either way.
      if (ref.hit && (std::fabs(ref.range / factor - s.min_range()) < 1e-5 ||
                      std::fabs(ref.range / factor - s.max_range()) < 1e-5))
        ill = true;
      if (ill) {
        ++c.skipped;
        continue;
      }
      ++c.compared;
      const float got = depth.at(u, v);
      if (!ref_valid) {
        EXPECT_TRUE(std::isnan(got)) << "pixel " << u << "," << v << " expected no return, got " << got;
        EXPECT_EQ(id_image.at(u, v), kNoId);
        continue;
      }
      ++c.hits;
      ASSERT_FALSE(std::isnan(got)) << "pixel " << u << "," << v << " expected " << ref.range / factor;
      EXPECT_NEAR(got, ref.range / factor, 1e-5) << "pixel " << u << "," << v;
      EXPECT_EQ(id_image.at(u, v), ids[static_cast<size_t>(ref.index)]);
    }
  }
}

// Rendered depth of analytic scenes equals the analytic ray distance (1e-5 m), radial and planar,
// at random poses, and again after instance pose updates.
TEST(RaycastScene, AnalyticScenesMatchSphereTracing) {
  auto rng = testing::test_rng();
  const int n = testing::property_cases(60);
  Comparison total;
  for (int i = 0; i < n; ++i) {
    RaycastScene scene;
    std::vector<PlacedShape> shapes;
    std::vector<int> ids;
    const int count = 1 + i % 3;
    for (int k = 0; k < count; ++k) {
      shapes.push_back({random_shape(rng, i + k), testing::random_pose(rng, 0.8)});
      ids.push_back(100 + k);
      const int part = shapes.back().shape.add_to(scene, ids.back());
      ASSERT_EQ(part, k);
      ASSERT_TRUE(scene.set_pose(part, shapes.back().X_WP));
    }
    scene.commit();
    DepthImage depth;
    IdImage id_image;
    for (int round = 0; round < 2; ++round) {
      for (DepthKind kind : {DepthKind::radial, DepthKind::planar}) {
        const Sensor s = testing::random_sensor(rng, kind, 32, 24);
        // Keep the sensor outside every shape (the oracle starts outside).
        bool inside = false;
        for (const auto& p : shapes) inside = inside || p.signed_distance(s.origin_W()) < 0.05;
        if (inside) continue;
        ASSERT_TRUE(scene.render(s, depth, id_image));
        compare_with_oracle(s, shapes, ids, depth, id_image, total);
      }
      // Move every part (instance transform update only) and compare again.
      for (int k = 0; k < count; ++k) {
        shapes[static_cast<size_t>(k)].X_WP = testing::random_pose(rng, 0.8);
        ASSERT_TRUE(scene.set_pose(k, shapes[static_cast<size_t>(k)].X_WP));
      }
      DepthImage stale;
      EXPECT_FALSE(scene.render(testing::random_sensor(rng, DepthKind::planar, 8, 6), stale, id_image));
      scene.commit();
    }
  }
  EXPECT_GT(total.hits, total.compared / 20);  // the test compares real hits, not only misses
  EXPECT_LT(total.skipped, total.compared / 20) << "too many ill-conditioned pixels for a meaningful test";
}

TEST(RaycastScene, MeshMatchesTheEquivalentBox) {
  // A closed box mesh (12 triangles) against the analytic box: same depths up to float rounding.
  const Vec3 half{0.3, 0.2, 0.5};
  std::vector<Vec3> vertices;
  for (int i = 0; i < 8; ++i)
    vertices.push_back({(i & 1) ? half.x : -half.x, (i & 2) ? half.y : -half.y, (i & 4) ? half.z : -half.z});
  std::vector<std::array<int, 3>> triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                               {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  auto rng = testing::test_rng();
  for (int i = 0; i < testing::property_cases(30); ++i) {
    RaycastScene mesh_scene, box_scene;
    const Pose X = testing::random_pose(rng, 0.5);
    mesh_scene.set_pose(mesh_scene.add_mesh(vertices, triangles, 7), X);
    box_scene.set_pose(box_scene.add_box(2 * half, 7), X);
    mesh_scene.commit();
    box_scene.commit();
    const Sensor s = testing::random_sensor(rng, i % 2 ? DepthKind::radial : DepthKind::planar, 40, 30);
    DepthImage dm, db;
    IdImage im, ib;
    ASSERT_TRUE(mesh_scene.render(s, dm, im));
    ASSERT_TRUE(box_scene.render(s, db, ib));
    int both = 0, differ = 0;
    for (size_t k = 0; k < dm.size(); ++k) {
      if (std::isnan(dm.pixels[k]) != std::isnan(db.pixels[k])) {
        ++differ;  // silhouette pixels may flip between float and double edge tests
        continue;
      }
      if (std::isnan(dm.pixels[k])) continue;
      ++both;
      EXPECT_NEAR(dm.pixels[k], db.pixels[k], 1e-4);
      EXPECT_EQ(im.pixels[k], 7);
    }
    EXPECT_LE(differ, 2);
    EXPECT_GT(both, 0);
  }
}

void expect_same_images(const DepthImage& a, const IdImage& ia, const DepthImage& b, const IdImage& ib) {
  for (size_t k = 0; k < a.size(); ++k) {
    if (std::isnan(b.pixels[k]))
      EXPECT_TRUE(std::isnan(a.pixels[k])) << "pixel " << k;
    else
      EXPECT_EQ(a.pixels[k], b.pixels[k]) << "pixel " << k;
    EXPECT_EQ(ia.pixels[k], ib.pixels[k]);
  }
}

// Restricting rays to where parts can project changes nothing, including for parts that straddle
// the sensor plane, lie behind the sensor or outside the image. World-axis-aligned boxes (their
// bounds are tight, so their silhouettes reach the projected rectangles' edges) around the
// sensor make both kinds of mistake visible.
TEST(RaycastScene, RoiRenderingEqualsFullImageRendering) {
  auto rng = testing::test_rng();
  RenderOptions full;
  full.restrict_to_parts = false;
  DepthImage d_roi, d_full;
  IdImage i_roi, i_full;
  for (int i = 0; i < testing::property_cases(100); ++i) {
    RaycastScene scene;
    const int count = 1 + i % 5;
    for (int k = 0; k < count; ++k) {
      const int part = random_shape(rng, k + i).add_to(scene, k);
      scene.set_pose(part, testing::random_pose(rng, 3.0));
      if (k == 3) scene.set_enabled(part, false);
    }
    scene.commit();
    const Sensor s = testing::random_sensor(rng, i % 2 ? DepthKind::radial : DepthKind::planar, 37, 29,
                                            testing::uniform_vec3(rng, -1, 1));
    ASSERT_TRUE(scene.render(s, d_roi, i_roi));
    ASSERT_TRUE(scene.render(s, d_full, i_full, full));
    expect_same_images(d_roi, i_roi, d_full, i_full);
  }
  for (int i = 0; i < testing::property_cases(200); ++i) {
    const Sensor s = testing::random_sensor(rng, i % 2 ? DepthKind::radial : DepthKind::planar, 37, 29);
    RaycastScene scene;
    for (int k = 0; k < 3; ++k)
      scene.set_pose(scene.add_box(testing::uniform_vec3(rng, 0.05, 0.8), k),
                     Pose::translation(s.origin_W() + testing::uniform_vec3(rng, -1.0, 1.0)));
    scene.commit();
    ASSERT_TRUE(scene.render(s, d_roi, i_roi));
    ASSERT_TRUE(scene.render(s, d_full, i_full, full));
    expect_same_images(d_roi, i_roi, d_full, i_full);
  }
}

Sensor straight_sensor(DepthKind kind, double min_range = 0.2, double max_range = 7.5) {
  Sensor::Config c;
  c.name = "cam";
  c.width = 31;
  c.height = 21;
  c.intrinsics = Intrinsics::from_fov(31, 21, 60);
  c.depth_kind = kind;
  c.min_range = min_range;
  c.max_range = max_range;
  return Sensor(c);  // at the origin, looking along world +z
}

TEST(RaycastScene, RangeLimitsMarginAndEnable) {
  RaycastScene scene;
  const int wall = scene.add_box({20, 20, 0.1}, 5);
  scene.set_pose(wall, Pose::translation({0, 0, 3.05}));  // front face at z = 3
  scene.commit();
  DepthImage depth;
  IdImage ids;
  for (DepthKind kind : {DepthKind::radial, DepthKind::planar}) {
    const Sensor s = straight_sensor(kind);
    ASSERT_TRUE(scene.render(s, depth, ids));
    for (int v = 0; v < s.height(); ++v)
      for (int u = 0; u < s.width(); ++u) {
        const double range = 3.0 / s.ray_S(u, v).z;
        EXPECT_NEAR(depth.at(u, v), range / s.range_factor(u, v), 1e-5);
        EXPECT_EQ(ids.at(u, v), 5);
      }
    // Pulled towards the sensor along the ray.
    RenderOptions pull;
    pull.pull_towards_sensor = 0.25;
    ASSERT_TRUE(scene.render(s, depth, ids, pull));
    for (int v = 0; v < s.height(); ++v)
      for (int u = 0; u < s.width(); ++u) {
        const double range = 3.0 / s.ray_S(u, v).z - 0.25;
        EXPECT_NEAR(depth.at(u, v), range / s.range_factor(u, v), 1e-5);
      }
    // Beyond max_range: no return. Nearer than min_range: blocks the view, no return.
    ASSERT_TRUE(scene.render(straight_sensor(kind, 0.2, 2.9), depth, ids));
    for (size_t k = 0; k < depth.size(); ++k) {
      EXPECT_TRUE(std::isnan(depth.pixels[k]));
      EXPECT_EQ(ids.pixels[k], kNoId);
    }
    ASSERT_TRUE(scene.render(straight_sensor(kind, 4.0, 7.5), depth, ids));
    for (size_t k = 0; k < depth.size(); ++k) EXPECT_TRUE(std::isnan(depth.pixels[k]));
  }
  // A disabled part is invisible; re-enabled it is back.
  const Sensor s = straight_sensor(DepthKind::planar);
  scene.set_enabled(wall, false);
  EXPECT_FALSE(scene.render(s, depth, ids));  // pending change
  scene.commit();
  ASSERT_TRUE(scene.render(s, depth, ids));
  for (size_t k = 0; k < depth.size(); ++k) EXPECT_TRUE(std::isnan(depth.pixels[k]));
  scene.set_enabled(wall, true);
  scene.commit();
  ASSERT_TRUE(scene.render(s, depth, ids));
  EXPECT_NEAR(depth.at(15, 10), 3.0, 1e-5);
}

TEST(RaycastScene, PartQueriesAndStatus) {
  RaycastScene scene;
  const int c = scene.add_capsule(0.1, 0.5, 3);
  EXPECT_EQ(scene.part_count(), 1);
  EXPECT_EQ(scene.part_id(c), 3);
  EXPECT_EQ(scene.part_bounds_P(c), Aabb::from_min_max({-0.1, -0.1, -0.35}, {0.1, 0.1, 0.35}));
  EXPECT_TRUE(scene.set_pose(c, Pose{Mat3::from_rpy(0, 1.5707963267948966, 0), {1, 2, 3}}));
  const Aabb w = scene.part_bounds_W(c);
  EXPECT_NEAR(w.min.x, 0.65, 1e-9);
  EXPECT_NEAR(w.max.z, 3.1, 1e-9);
  EXPECT_FALSE(scene.set_pose(5, Pose{}));
  EXPECT_FALSE(scene.set_pose(c, Pose{Mat3{}, {NAN, 0, 0}}));
  Pose skew;
  skew.R.m[0][1] = 0.5;
  EXPECT_FALSE(scene.set_pose(c, skew));
  EXPECT_FALSE(scene.set_enabled(-1, true));
  EXPECT_TRUE(scene.part_enabled(c));
}

TEST(RaycastScene, InvalidPartsThrow) {
  RaycastScene scene;
  EXPECT_EQ(testing::error_of([&] { scene.add_sphere(-1, 0); }),
            "RaycastScene: sphere radius must be positive, got -1");
  EXPECT_EQ(testing::error_of([&] {
              scene.add_box({1, 0, 1}, 0);
            }),
            "RaycastScene: box size y must be positive, got 0");
  EXPECT_EQ(testing::error_of([&] { scene.add_capsule(0.1, -1, 0); }),
            "RaycastScene: capsule length must be non-negative, got -1");
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<std::array<int, 3>> t = {{0, 1, 3}};
  EXPECT_EQ(testing::error_of([&] { scene.add_mesh(v, t, 0); }), "RaycastScene: mesh triangle index 3 outside [0, 3)");
  EXPECT_EQ(scene.part_count(), 0);
}

TEST(RaycastScene, ConcurrentRendersEqualSerialOnes) {
  auto rng = testing::test_rng();
  RaycastScene scene;
  for (int k = 0; k < 6; ++k) scene.set_pose(random_shape(rng, k).add_to(scene, k), testing::random_pose(rng, 1));
  scene.commit();
  std::vector<Sensor> sensors;
  for (int k = 0; k < 4; ++k)
    sensors.push_back(testing::random_sensor(rng, k % 2 ? DepthKind::radial : DepthKind::planar, 64, 48));
  std::vector<DepthImage> serial(4), parallel(4);
  std::vector<IdImage> ids(4), ids_parallel(4);
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(scene.render(sensors[k], serial[k], ids[k]));
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      for (int rep = 0; rep < 5; ++rep) scene.render(sensors[k], parallel[k], ids_parallel[k]);
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 4; ++k) {
    for (size_t p = 0; p < serial[k].size(); ++p) {
      if (std::isnan(serial[k].pixels[p]))
        EXPECT_TRUE(std::isnan(parallel[k].pixels[p]));
      else
        EXPECT_EQ(serial[k].pixels[p], parallel[k].pixels[p]);
    }
    EXPECT_EQ(ids[k].pixels, ids_parallel[k].pixels);
  }
}

TEST(RaycastScene, RenderWithItsOwnScratchAllocatesNothingOnAThreadThatNeverRendered) {
  // A per-cycle caller on a thread pool: the task that renders a sensor may land on a thread that
  // has not rendered before. With the caller's scratch warmed up, that thread allocates nothing.
  auto rng = testing::test_rng();
  RaycastScene scene;
  for (int k = 0; k < 6; ++k) scene.set_pose(random_shape(rng, k).add_to(scene, k), testing::random_pose(rng, 1));
  scene.commit();
  const Sensor sensor = testing::random_sensor(rng, DepthKind::radial, 64, 48);
  DepthImage depth, expected;
  IdImage ids, expected_ids;
  RenderScratch scratch;
  ASSERT_TRUE(scene.render(sensor, expected, expected_ids, {}, &scratch));
  std::uint64_t allocations = 1;
  bool rendered = false;
  depth = expected;
  ids = expected_ids;
  std::thread fresh([&] {
    const auto before = testing::allocation_count();
    rendered = scene.render(sensor, depth, ids, {}, &scratch);
    allocations = testing::allocation_count() - before;
  });
  fresh.join();
  ASSERT_TRUE(rendered);
  EXPECT_EQ(allocations, 0u) << (testing::counts_every_malloc() ? "malloc" : "operator new");
  EXPECT_EQ(ids.pixels, expected_ids.pixels);
}

}  // namespace
}  // namespace cellwatch
