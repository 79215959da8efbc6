// GJK's support mapping: every SIMD target against the scalar reference (the same extent bit for
// bit, the same first index), over point sets of every length, with ties (repeated points, points
// on a common face) placed before, inside and after the first full vector.
#include "kernels/support_point.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "kernels/simd_targets.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::uniform;

TEST(SupportPoint, EveryTargetFindsTheReferencesFirstFarthestPoint) {
  auto rng = testing::test_rng();
  int ties = 0, late = 0;
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    SCOPED_TRACE(simd::target_name(target));
    for (int c = 0; c < testing::property_cases(3000); ++c) {
      const int count = 1 + c % 40;
      std::vector<Vec3> points(count);
      const Vec3 centre = testing::uniform_in_box(rng, Aabb::from_center_size({}, {8, 8, 8}));
      for (Vec3& p : points) p = centre + uniform(rng, 0, 2) * testing::uniform_on_sphere(rng);
      Vec3 u = testing::uniform_on_sphere(rng);
      if (c % 3 == 0) {
        // Ties: copies of one point at several places, or a box's corners along an axis.
        const Vec3 top = points[static_cast<size_t>(c) % points.size()];
        for (int k = 0; k < 3; ++k) points[static_cast<size_t>(c * 7 + k * 5) % points.size()] = top;
      } else if (c % 3 == 1) {
        for (Vec3& p : points) p = {p.x < centre.x ? -1.0 : 1.0, p.y < centre.y ? -2.0 : 2.0, p.z};
        u = {0, 1, 0};
      }
      const SupportPoint simd = support_point(points, u);
      const SupportPoint ref = reference::support_point(points, u);
      ASSERT_EQ(simd.index, ref.index) << "case " << c << " count " << count;
      ASSERT_EQ(simd.extent, ref.extent) << "case " << c << " count " << count;
      // The reference against the definition: nothing farther, nothing as far before it.
      ASSERT_LT(ref.index, points.size());
      ASSERT_EQ(dot(points[ref.index], u), ref.extent);
      int at_extent = 0;
      for (size_t i = 0; i < points.size(); ++i) {
        ASSERT_LE(dot(points[i], u), ref.extent);
        if (i < ref.index) {
          ASSERT_LT(dot(points[i], u), ref.extent);
        }
        at_extent += dot(points[i], u) == ref.extent;
      }
      ties += at_extent > 1;
      late += ref.index >= 4;
    }
  }
  simd::force_target(0);
  EXPECT_GT(ties, testing::property_cases(3000) / 10);
  EXPECT_GT(late, 0);  // found past the first vector
}

}  // namespace
}  // namespace cellwatch
