// The voxel layer's row kernel: every SIMD target against the scalar reference (exactly), and the
// reference against the half-spaces themselves (points just inside the interval are in every
// half-space, points just outside it are not).
#include "kernels/row_interval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "kernels/simd_targets.h"
#include "tests/kernels/random_polytopes.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::Rng;
using testing::uniform;

// Random half-spaces x n_x + z n_z <= t in the kernel's layout, `upper`, `lower - upper` and
// `count - lower` of each kind; most rows keep an interval, some are cut off by a flat one.
struct RandomRow {
  std::vector<double> t, nz, inv_nx, nx;
  int upper = 0, lower = 0, count = 0;
  double z = 0;

  RandomRow(Rng& rng, int ups, int lows, int flats) {
    z = uniform(rng, -2, 2);
    auto add = [&](double nxq) {
      const double nzq = uniform(rng, -1, 1);
      // Through a point near (0, z), so that the bounds cross sometimes and mostly do not.
      const double x0 = uniform(rng, -1, 1) + (nxq > 0 ? 1.5 : nxq < 0 ? -1.5 : 0);
      nx.push_back(nxq), nz.push_back(nzq), inv_nx.push_back(nxq == 0 ? 0 : 1 / nxq);
      t.push_back(x0 * nxq + (z + (nxq == 0 ? uniform(rng, -0.1, 2) : 0)) * nzq + (nxq == 0 ? 0.05 : 0));
    };
    for (int q = 0; q < ups; ++q) add(uniform(rng, 1e-3, 1));
    for (int q = 0; q < lows; ++q) add(-uniform(rng, 1e-3, 1));
    for (int q = 0; q < flats; ++q) add(0);
    upper = ups, lower = ups + lows, count = ups + lows + flats;
  }
  RowPlanes planes() const { return {t.data(), nz.data(), inv_nx.data(), upper, lower, count}; }
  bool inside(double x) const {
    for (int q = 0; q < count; ++q)
      if (x * nx[q] + z * nz[q] > t[q] + 1e-9) return false;
    return true;
  }
};

TEST(RowInterval, EveryTargetAgreesWithTheScalarReference) {
  auto rng = testing::test_rng();
  int kept = 0, cut = 0;
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    SCOPED_TRACE(simd::target_name(target));
    for (int c = 0; c < testing::property_cases(3000); ++c) {
      // Every tail length of each part, empty parts included.
      const RandomRow row(rng, c % 19, (c / 19) % 13, (c / 7) % 5 == 0 ? c % 6 : 0);
      const RowInterval simd = row_interval(row.planes(), row.z);
      const RowInterval ref = reference::row_interval(row.planes(), row.z);
      ASSERT_EQ(simd.lo <= simd.hi, ref.lo <= ref.hi) << c;
      if (ref.lo <= ref.hi) {
        ASSERT_EQ(simd.lo, ref.lo) << c;
        ASSERT_EQ(simd.hi, ref.hi) << c;
        ++kept;
      } else {
        ++cut;
      }
    }
  }
  simd::force_target(0);
  EXPECT_GT(kept, 0);
  EXPECT_GT(cut, 0);
}

TEST(RowInterval, TheReferenceKeepsExactlyThePointsInEveryHalfSpace) {
  auto rng = testing::test_rng();
  for (int c = 0; c < testing::property_cases(3000); ++c) {
    const RandomRow row(rng, c % 9, (c / 9) % 7, c % 4 == 0 ? 2 : 0);
    const RowInterval r = reference::row_interval(row.planes(), row.z);
    if (r.lo <= r.hi) {
      for (int s = 0; s <= 8; ++s) {
        const double x = std::isfinite(r.lo) && std::isfinite(r.hi) ? r.lo + (r.hi - r.lo) * s / 8
                         : std::isfinite(r.lo) ? r.lo + s : std::isfinite(r.hi) ? r.hi - s : s - 4.0;
        ASSERT_TRUE(row.inside(x)) << c << " x " << x;
      }
      if (std::isfinite(r.lo)) {
        ASSERT_FALSE(row.inside(r.lo - 1e-6)) << c;
      }
      if (std::isfinite(r.hi)) {
        ASSERT_FALSE(row.inside(r.hi + 1e-6)) << c;
      }
    } else {
      // Cut off: no x of a fine sweep over the bounds' span is in every half-space.
      for (int s = -400; s <= 400; ++s) ASSERT_FALSE(row.inside(s * 0.01)) << c << " x " << s * 0.01;
    }
  }
}

}  // namespace
}  // namespace cellwatch
