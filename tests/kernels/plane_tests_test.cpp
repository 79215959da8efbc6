// The point-in-polytope kernel: every SIMD target against the scalar reference (the same first
// plane), over plane sets of every length and points inside, outside and on the boundary.
#include "kernels/plane_tests.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "kernels/simd_targets.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::uniform;

TEST(PlaneTests, EveryTargetFindsTheReferencesFirstPlaneBeyond) {
  auto rng = testing::test_rng();
  int inside = 0, outside = 0, late = 0;
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    SCOPED_TRACE(simd::target_name(target));
    for (int c = 0; c < testing::property_cases(2000); ++c) {
      // Planes tangent to a ball (a polytope around it); points inside, near and beyond it.
      const int count = c % 50;
      std::vector<Plane> planes(count);
      const Vec3 centre = testing::uniform_in_box(rng, Aabb::from_center_size({}, {8, 8, 8}));
      for (Plane& pl : planes) {
        pl.normal = testing::uniform_on_sphere(rng);
        pl.offset = dot(pl.normal, centre) + uniform(rng, 0.5, 1.0);
      }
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

}  // namespace
}  // namespace cellwatch
