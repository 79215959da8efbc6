// Passes over point columns: every SIMD target against the scalar reference bit for bit (every
// tail length), and the reference against a direct computation.
#include "kernels/column_passes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "kernels/simd_targets.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::uniform;

// Runs check(count, x, y, z) on every target over random columns of every length 0..40 (1..40
// with `nonempty`).
template <typename Check>
void on_every_target(bool nonempty, Check&& check) {
  auto rng = testing::test_rng();
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    SCOPED_TRACE(simd::target_name(target));
    for (int c = 0; c < testing::property_cases(200); ++c) {
      const int count = c % 41 + (nonempty && c % 41 == 0);  // full vectors and every tail length
      std::vector<double> x(count), y(count), z(count);
      for (int i = 0; i < count; ++i) x[i] = uniform(rng, -5, 5), y[i] = uniform(rng, -5, 5), z[i] = uniform(rng, -5, 5);
      check(rng, count, x, y, z);
      if (::testing::Test::HasFatalFailure()) break;
    }
  }
  simd::force_target(0);
}

TEST(ColumnPasses, LargestDotOnEveryTargetAgreesWithTheScalarReferenceBitForBit) {
  on_every_target(false, [](testing::Rng& rng, int count, const auto& x, const auto& y, const auto& z) {
    const Vec3 n = testing::uniform_on_sphere(rng);
    const double simd = largest_dot(n, x.data(), y.data(), z.data(), x.size());
    double brute = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < count; ++i) brute = std::max(brute, (n.x * x[i] + n.y * y[i]) + n.z * z[i]);
    ASSERT_EQ(simd, reference::largest_dot(n, x.data(), y.data(), z.data(), x.size())) << "count " << count;
    ASSERT_EQ(simd, brute) << "count " << count;
  });
}

TEST(ColumnPasses, PlaneDistancesOnEveryTargetAgreeWithTheScalarReferenceBitForBit) {
  on_every_target(false, [](testing::Rng& rng, int count, const auto& x, const auto& y, const auto& z) {
    const Vec3 n = testing::uniform_on_sphere(rng);
    const double level = count % 3 == 0 ? 0.0 : uniform(rng, -3, 3);
    std::vector<double> simd(count + 1, 7.0), ref(count + 1, 7.0);  // one past the end: untouched
    const double top = plane_distances(n, level, x.data(), y.data(), z.data(), x.size(), simd.data());
    const double ref_top = reference::plane_distances(n, level, x.data(), y.data(), z.data(), x.size(), ref.data());
    ASSERT_EQ(top, ref_top) << "count " << count;
    double brute = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < count; ++i) {
      ASSERT_EQ(simd[i], ref[i]) << "count " << count << " i " << i;
      ASSERT_EQ(ref[i], ((n.x * x[i] + n.y * y[i]) + n.z * z[i]) - level) << i;
      brute = std::max(brute, ref[i]);
    }
    ASSERT_EQ(simd[count], 7.0);
    ASSERT_EQ(top, brute);
    // largest_dot is the same pass at level 0.
    if (level == 0) {
      ASSERT_EQ(top, largest_dot(n, x.data(), y.data(), z.data(), x.size()));
    }
  });
}

TEST(ColumnPasses, ColumnBoundsOnEveryTargetAreTheScalarReferencesAndTheBox) {
  on_every_target(true, [](testing::Rng&, int count, const auto& x, const auto& y, const auto& z) {
    Vec3 lo, hi, ref_lo, ref_hi;
    column_bounds(x.data(), y.data(), z.data(), x.size(), lo, hi);
    reference::column_bounds(x.data(), y.data(), z.data(), x.size(), ref_lo, ref_hi);
    for (int a = 0; a < 3; ++a) {
      ASSERT_EQ(lo[a], ref_lo[a]) << "count " << count;
      ASSERT_EQ(hi[a], ref_hi[a]) << "count " << count;
    }
    ASSERT_EQ(lo.x, *std::min_element(x.begin(), x.end()));
    ASSERT_EQ(hi.y, *std::max_element(y.begin(), y.end()));
    ASSERT_EQ(lo.z, *std::min_element(z.begin(), z.end()));
  });
}

}  // namespace
}  // namespace cellwatch
