#include "sensors/shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "sensors/mesh_file.h"
#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::uniform;

std::shared_ptr<TriangleMesh> box_mesh(const Vec3& half) {
  auto m = std::make_shared<TriangleMesh>();
  for (int i = 0; i < 8; ++i)
    m->vertices.push_back({(i & 1) ? half.x : -half.x, (i & 2) ? half.y : -half.y, (i & 4) ? half.z : -half.z});
  m->triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                  {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

TEST(Shape, SignedDistancesAtKnownPoints) {
  const Shape box = Shape::box({2, 4, 6});
  EXPECT_DOUBLE_EQ(box.signed_distance({0, 0, 0}), -1);
  EXPECT_DOUBLE_EQ(box.signed_distance({2, 0, 0}), 1);
  EXPECT_DOUBLE_EQ(box.signed_distance({4, 5, 3}), std::sqrt(9.0 + 9.0));
  const Shape cyl = Shape::cylinder(1, 2);
  EXPECT_DOUBLE_EQ(cyl.signed_distance({0, 0, 0}), -1);
  EXPECT_DOUBLE_EQ(cyl.signed_distance({0, 0, 3}), 2);
  EXPECT_DOUBLE_EQ(cyl.signed_distance({4, 0, 5}), 5);
  EXPECT_DOUBLE_EQ(cyl.signed_distance({0.5, 0, 0.8}), -0.2);
  const Shape cap = Shape::capsule(0.5, 2);  // hemisphere centres at z = +-1
  EXPECT_DOUBLE_EQ(cap.signed_distance({0, 0, 2}), 0.5);
  EXPECT_DOUBLE_EQ(cap.signed_distance({1, 0, 0.3}), 0.5);
  EXPECT_EQ(cap.bounds(), Aabb::from_min_max({-0.5, -0.5, -1.5}, {0.5, 0.5, 1.5}));
  EXPECT_DOUBLE_EQ(Shape::sphere(2).signed_distance({0, 3, 0}), 1);
}

TEST(Shape, VolumesAndUniformSamples) {
  auto rng = testing::test_rng();
  const Shape shapes[] = {Shape::box({0.4, 0.6, 1.0}), Shape::sphere(0.3), Shape::cylinder(0.2, 0.9),
                          Shape::capsule(0.25, 0.5), Shape::from_mesh(box_mesh({0.2, 0.3, 0.5}))};
  for (const Shape& s : shapes) {
    // Monte Carlo volume in the bounds against volume().
    const Aabb b = s.bounds();
    int in = 0;
    const int n = testing::property_cases(20000);
    for (int i = 0; i < n; ++i) {
      const Vec3 p{uniform(rng, b.min.x, b.max.x), uniform(rng, b.min.y, b.max.y), uniform(rng, b.min.z, b.max.z)};
      in += s.contains(p) ? 1 : 0;
    }
    const double frac = s.volume() / b.volume();
    EXPECT_NEAR(double(in) / n, frac, 5 * std::sqrt(std::max(frac * (1 - frac), 0.0) / n) + 1e-9) << to_string(s.type);
    std::vector<Vec3> pts;
    s.sample_interior(rng, 2000, pts);
    ASSERT_EQ(pts.size(), 2000u);
    Vec3 mean;
    for (const Vec3& p : pts) {
      EXPECT_TRUE(s.contains(p));
      mean += p / 2000.0;
    }
    EXPECT_LT(norm(mean), 0.03) << to_string(s.type);  // all shapes are symmetric about the origin
  }
}

// The mesh's signed distance (nearest triangle, winding-number sign) equals the analytic box's.
TEST(Shape, MeshSignedDistanceMatchesTheBox) {
  auto rng = testing::test_rng();
  const Vec3 half{0.3, 0.5, 0.2};
  const Shape mesh = Shape::from_mesh(box_mesh(half));
  const Shape box = Shape::box(2 * half);
  EXPECT_NEAR(mesh.volume(), box.volume(), 1e-12);
  for (int i = 0; i < testing::property_cases(2000); ++i) {
    const Vec3 p = testing::uniform_vec3(rng, -1, 1);
    EXPECT_NEAR(mesh.signed_distance(p), box.signed_distance(p), 1e-12);
  }
}

TEST(MeshFile, LoadsStlAndObjWithScale) {
  const std::string dir = testing::temp_dir();
  const auto cube = box_mesh({0.5, 0.5, 0.5});
  {
    std::ofstream stl(dir + "/cube.stl");
    stl << "solid cube\n";
    for (const auto& t : cube->triangles) {
      stl << " facet normal 0 0 0\n  outer loop\n";
      for (int k : t) {
        const Vec3& v = cube->vertices[static_cast<size_t>(k)];
        stl << "   vertex " << v.x << " " << v.y << " " << v.z << "\n";
      }
      stl << "  endloop\n endfacet\n";
    }
    stl << "endsolid cube\n";
    std::ofstream obj(dir + "/tet.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  const auto m = load_mesh_file(dir + "/cube.stl", {2, 1, 0.5});
  const Shape s = Shape::from_mesh(m);
  EXPECT_NEAR(s.volume(), 1.0, 1e-9);  // unit cube scaled 2 x 1 x 0.5
  EXPECT_EQ(s.bounds(), Aabb::from_min_max({-1, -0.5, -0.25}, {1, 0.5, 0.25}));
  EXPECT_EQ(m->vertices.size(), 8u);  // identical vertices joined
  const auto t = load_mesh_file(dir + "/tet.obj");
  EXPECT_NEAR(Shape::from_mesh(t).volume(), 1.0 / 6, 1e-12);
  EXPECT_NEAR(norm(volume_centroid(*t) - Vec3{0.25, 0.25, 0.25}), 0, 1e-12);
  // Mirroring keeps the surface outward.
  EXPECT_NEAR(Shape::from_mesh(load_mesh_file(dir + "/tet.obj", {-1, 1, 1})).volume(), 1.0 / 6, 1e-12);
  const std::string missing = testing::error_of([&] { load_mesh_file(dir + "/none.stl"); });
  EXPECT_EQ(missing.rfind(dir + "/none.stl: cannot read mesh: ", 0), 0u) << missing;
}

}  // namespace
}  // namespace cellwatch
