// Compiled once per Highway target (foreach_target.h re-includes this file); the HWY_ONCE part at
// the end holds the dispatching entry point and the scalar reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/plane_tests.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <cstddef>
#include <type_traits>

#include "kernels/convex_polytope.h"

// The kernel reads planes as groups of four doubles (normal x, y, z, offset).
static_assert(sizeof(cellwatch::Plane) == 4 * sizeof(double) && std::is_standard_layout_v<cellwatch::Plane>);

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

std::size_t FirstPlaneBeyond(const double* planes, std::size_t count, double px, double py, double pz, double tolerance) {
  const hn::ScalableTag<double> d;
  const std::size_t lanes = hn::Lanes(d);
  const auto vx = hn::Set(d, px), vy = hn::Set(d, py), vz = hn::Set(d, pz), vt = hn::Set(d, tolerance);
  std::size_t i = 0;
  for (; i + lanes <= count; i += lanes) {
    hn::Vec<decltype(d)> nx, ny, nz, off;
    hn::LoadInterleaved4(d, planes + 4 * i, nx, ny, nz, off);
    const auto s = hn::Sub(hn::Add(hn::Add(hn::Mul(nx, vx), hn::Mul(ny, vy)), hn::Mul(nz, vz)), off);
    const auto beyond = hn::Gt(s, vt);
    if (!hn::AllFalse(d, beyond)) return i + static_cast<std::size_t>(hn::FindFirstTrue(d, beyond));
  }
  for (; i < count; ++i) {
    const double* q = planes + 4 * i;
    if ((q[0] * px + q[1] * py + q[2] * pz) - q[3] > tolerance) return i;
  }
  return count;
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/plane_tests.h"

namespace cellwatch {

HWY_EXPORT(FirstPlaneBeyond);

std::size_t first_plane_beyond(std::span<const Plane> planes, const Vec3& p, double tolerance) {
  if (planes.empty()) return 0;
  return HWY_DYNAMIC_DISPATCH(FirstPlaneBeyond)(&planes[0].normal.x, planes.size(), p.x, p.y, p.z, tolerance);
}

namespace reference {

std::size_t first_plane_beyond(std::span<const Plane> planes, const Vec3& p, double tolerance) {
  for (std::size_t k = 0; k < planes.size(); ++k)
    if (planes[k].signed_distance(p) > tolerance) return k;
  return planes.size();
}

}  // namespace reference
}  // namespace cellwatch
#endif  // HWY_ONCE
