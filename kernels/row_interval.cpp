// Compiled once per Highway target (foreach_target.h re-includes this file); the HWY_ONCE part at
// the end holds the dispatching entry point and the scalar reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/row_interval.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <cmath>

#include "kernels/row_interval.h"

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Writes the interval to lo and hi (a struct return does not cross the dispatch table portably).
void RowIntervalOf(const double* t, const double* nz, const double* inv_nx, int upper, int lower, int count, double z,
                   double* lo, double* hi) {
  const hn::ScalableTag<double> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto vz = hn::Set(d, z);
  // Flat half-spaces first: one that excludes the row ends it.
  {
    auto out = hn::FirstN(d, 0);  // no lane set
    int q = lower;
    for (; q + lanes <= count; q += lanes)
      out = hn::Or(out, hn::Lt(hn::Sub(hn::LoadU(d, t + q), hn::Mul(hn::LoadU(d, nz + q), vz)), hn::Zero(d)));
    bool excluded = !hn::AllFalse(d, out);
    for (; q < count; ++q) excluded |= t[q] - nz[q] * z < 0;
    if (excluded) {
      *lo = INFINITY, *hi = -INFINITY;
      return;
    }
  }
  auto bound = [&](int q) { return hn::Mul(hn::Sub(hn::LoadU(d, t + q), hn::Mul(hn::LoadU(d, nz + q), vz)), hn::LoadU(d, inv_nx + q)); };
  // Reductions only over vectors that held bounds (Highway 1.0's EMU128 Min/MaxOfLanes start from
  // the largest/lowest finite double, not from +-inf).
  double x_hi = INFINITY, x_lo = -INFINITY;
  int q = 0;
  if (upper >= lanes) {
    auto m = bound(0);
    for (q = lanes; q + lanes <= upper; q += lanes) m = hn::Min(m, bound(q));
    x_hi = hn::GetLane(hn::MinOfLanes(d, m));
  }
  for (; q < upper; ++q) {
    const double b = (t[q] - nz[q] * z) * inv_nx[q];
    x_hi = b < x_hi ? b : x_hi;
  }
  q = upper;
  if (lower - upper >= lanes) {
    auto m = bound(upper);
    for (q = upper + lanes; q + lanes <= lower; q += lanes) m = hn::Max(m, bound(q));
    x_lo = hn::GetLane(hn::MaxOfLanes(d, m));
  }
  for (; q < lower; ++q) {
    const double b = (t[q] - nz[q] * z) * inv_nx[q];
    x_lo = b > x_lo ? b : x_lo;
  }
  *lo = x_lo, *hi = x_hi;
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace cellwatch {

HWY_EXPORT(RowIntervalOf);

RowInterval row_interval(const RowPlanes& p, double z) {
  RowInterval r;
  HWY_DYNAMIC_DISPATCH(RowIntervalOf)(p.t, p.nz, p.inv_nx, p.upper, p.lower, p.count, z, &r.lo, &r.hi);
  return r;
}

namespace reference {

RowInterval row_interval(const RowPlanes& p, double z) {
  for (int q = p.lower; q < p.count; ++q)
    if (p.t[q] - p.nz[q] * z < 0) return {INFINITY, -INFINITY};
  RowInterval r{-INFINITY, INFINITY};
  for (int q = 0; q < p.upper; ++q) r.hi = std::fmin(r.hi, (p.t[q] - p.nz[q] * z) * p.inv_nx[q]);
  for (int q = p.upper; q < p.lower; ++q) r.lo = std::fmax(r.lo, (p.t[q] - p.nz[q] * z) * p.inv_nx[q]);
  return r;
}

}  // namespace reference
}  // namespace cellwatch
#endif  // HWY_ONCE
