// Compiled once per Highway target (foreach_target.h re-includes this file); the HWY_ONCE part at
// the end holds the dispatching entry point and the scalar reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/largest_dot.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <algorithm>
#include <cstddef>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

double LargestDot(double nx, double ny, double nz, const double* x, const double* y, const double* z,
                  std::size_t count) {
  const hn::ScalableTag<double> d;
  const std::size_t lanes = hn::Lanes(d);
  constexpr double kLow = -std::numeric_limits<double>::infinity();
  auto best = hn::Set(d, kLow);
  const auto vx = hn::Set(d, nx), vy = hn::Set(d, ny), vz = hn::Set(d, nz);
  std::size_t i = 0;
  for (; i + lanes <= count; i += lanes) {
    const auto dot = hn::Add(hn::Add(hn::Mul(vx, hn::LoadU(d, x + i)), hn::Mul(vy, hn::LoadU(d, y + i))),
                             hn::Mul(vz, hn::LoadU(d, z + i)));
    best = hn::Max(best, dot);
  }
  // Only a vector that held dots is reduced: Highway 1.0's EMU128 MaxOfLanes starts from the lowest
  // finite double, so an all -inf vector (no full vector, e.g. count 0) would give that, not -inf.
  double result = i > 0 ? hn::GetLane(hn::MaxOfLanes(d, best)) : kLow;
  for (; i < count; ++i) result = std::max(result, (nx * x[i] + ny * y[i]) + nz * z[i]);
  return result;
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/largest_dot.h"

namespace cellwatch {

HWY_EXPORT(LargestDot);

double largest_dot(const Vec3& n, const double* x, const double* y, const double* z, std::size_t count) {
  return HWY_DYNAMIC_DISPATCH(LargestDot)(n.x, n.y, n.z, x, y, z, count);
}

namespace reference {

double largest_dot(const Vec3& n, const double* x, const double* y, const double* z, std::size_t count) {
  double result = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) result = std::max(result, (n.x * x[i] + n.y * y[i]) + n.z * z[i]);
  return result;
}

}  // namespace reference
}  // namespace cellwatch
#endif  // HWY_ONCE
