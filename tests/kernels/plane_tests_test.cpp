// The point-in-polytope kernel: every SIMD target against the scalar reference (the same first
// plane), over plane sets of every length and points inside, outside and on the boundary.
#include "kernels/plane_tests.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "kernels/simd_targets.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::uniform;

// `count` planes with random normals, each `near` to 1 m beyond `centre` (a polytope around it).
std::vector<Plane> planes_around(std::mt19937_64& rng, int count, const Vec3& centre, double near) {
  std::vector<Plane> planes(count);
  for (Plane& pl : planes) {
    pl.normal = testing::uniform_on_sphere(rng);
    pl.offset = dot(pl.normal, centre) + uniform(rng, near, 1.0);
  }
  return planes;
}

TEST(PlaneTests, EveryTargetFindsTheReferencesFirstPlaneBeyond) {
  auto rng = testing::test_rng();
  int inside = 0, outside = 0, late = 0;
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    SCOPED_TRACE(simd::target_name(target));
    for (int c = 0; c < testing::property_cases(2000); ++c) {
      // Planes tangent to a ball (a polytope around it); points inside, near and beyond it.
      const int count = c % 50;
      const Vec3 centre = testing::uniform_in_box(rng, Aabb::from_center_size({}, {8, 8, 8}));
      std::vector<Plane> planes = planes_around(rng, count, centre, 0.5);
      const double tolerance = c % 3 == 0 ? 0.0 : 1e-6;
      const Vec3 p = centre + uniform(rng, 0, 1.3) * testing::uniform_on_sphere(rng);
      // Half the cases put the point exactly on a plane pushed by the tolerance (on the boundary).
      if (count > 0 && c % 2 == 0) {
        Plane& pl = planes[static_cast<size_t>(c) % planes.size()];
        pl.offset = dot(pl.normal, p) - tolerance;
      }
      const size_t simd = first_plane_beyond(planes, p, tolerance);
      const size_t ref = reference::first_plane_beyond(planes, p, tolerance);
      ASSERT_EQ(simd, ref) << "case " << c << " count " << count;
      ASSERT_EQ(within_planes(planes, p, tolerance), ref == planes.size());
      // The reference against the definition: no plane before it excludes p, it does.
      for (size_t k = 0; k < ref; ++k) ASSERT_LE(planes[k].signed_distance(p), tolerance);
      if (ref < planes.size()) {
        ASSERT_GT(planes[ref].signed_distance(p), tolerance);
        ++outside;
        late += ref >= 4;
      } else {
        ++inside;
      }
    }
  }
  simd::force_target(0);
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);
  EXPECT_GT(late, 0);  // found past the first vector of planes
}

TEST(PlaneTests, ABoxWithinThePlanesHasEveryPointWithinThem) {
  auto rng = testing::test_rng();
  int within = 0, beyond = 0, tangent_within = 0;
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    SCOPED_TRACE(simd::target_name(target));
    for (int c = 0; c < testing::property_cases(2000); ++c) {
      const int count = c % 40;
      const Vec3 centre = testing::uniform_in_box(rng, Aabb::from_center_size({}, {8, 8, 8}));
      std::vector<Plane> planes = planes_around(rng, count, centre, 0.3);
      const double tolerance = c % 3 == 0 ? 0.0 : 1e-6;
      const Vec3 lo = centre + Vec3{uniform(rng, -0.6, 0), uniform(rng, -0.6, 0), uniform(rng, -0.6, 0)};
      const Aabb box = Aabb::from_min_max(lo, lo + Vec3{uniform(rng, 0, 0.6), uniform(rng, 0, 0.6), uniform(rng, 0, 0.6)});
      // Every third case makes one plane touch the box's farthest corner (pushed by the tolerance,
      // or 1 nm inside it): the margin's edge.
      if (count > 0 && c % 3 == 1) {
        Plane& pl = planes[static_cast<size_t>(c) % planes.size()];
        const Vec3 far{pl.normal.x > 0 ? box.max.x : box.min.x, pl.normal.y > 0 ? box.max.y : box.min.y,
                       pl.normal.z > 0 ? box.max.z : box.min.z};
        pl.offset = dot(pl.normal, far) - tolerance + (c % 2 ? 1e-9 : 0.0);
      }
      const size_t simd = first_plane_beyond_box(planes, box, tolerance);
      ASSERT_EQ(simd, reference::first_plane_beyond_box(planes, box, tolerance)) << "case " << c;
      if (simd < planes.size()) {
        ++beyond;
        continue;
      }
      ++within;
      tangent_within += count > 0 && c % 3 == 1;
      // The promise: every corner and random point of the box passes the point test.
      for (int k = 0; k < 8; ++k) {
        const Vec3 corner{k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z};
        ASSERT_TRUE(within_planes(planes, corner, tolerance)) << "case " << c << " corner " << k;
      }
      for (int k = 0; k < 20; ++k) ASSERT_TRUE(within_planes(planes, testing::uniform_in_box(rng, box), tolerance));
    }
    // No shortcut for an infinite or empty box: plane 0, so the caller asks the vertices.
    const std::vector<Plane> one = {{{1, 0, 0}, 1.0}};
    EXPECT_EQ(first_plane_beyond_box(one, Aabb::from_min_max({0, 0, 0}, {Aabb::kInf, 0, 0}), 0.0), 0u);
    EXPECT_EQ(first_plane_beyond_box(one, Aabb{}, 0.0), 0u);
  }
  simd::force_target(0);
  EXPECT_GT(within, 0);
  EXPECT_GT(beyond, 0);
  EXPECT_GT(tangent_within, 0);  // a plane 1 nm beyond the corner still lets the box pass
}

}  // namespace
}  // namespace cellwatch
