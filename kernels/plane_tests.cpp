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

#ifndef CELLWATCH_PLANE_TESTS_ONCE
#define CELLWATCH_PLANE_TESTS_ONCE
#include <cmath>
namespace cellwatch {
inline constexpr double kBoxMargin = 1e-12;
// One plane (four doubles) against a box (centre c, half sizes h), in the kernel's order of
// operations: the scalar tail of every target and the reference.
inline bool box_plane_beyond(const double* q, const double* c, const double* h, double tolerance) {
  const double nc = (q[0] * c[0] + q[1] * c[1]) + q[2] * c[2];
  const double reach = (std::fabs(q[0]) * h[0] + std::fabs(q[1]) * h[1]) + std::fabs(q[2]) * h[2];
  const double s = (nc - q[3]) + reach;
  const double scale = (std::fabs(nc) + reach) + std::fabs(q[3]);
  return s + kBoxMargin * scale > tolerance;
}
}  // namespace cellwatch
#endif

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

// Per plane: the box's farthest reach beyond it, s = (n.c - offset) + |n|.h, against the
// tolerance less 10^-12 of the plane's scale |n.c| + |n|.h + |offset| (the margin that makes a
// passing box imply passing vertices, whatever their round-off).
std::size_t FirstPlaneBeyondBox(const double* planes, std::size_t count, const double* c, const double* h,
                                double tolerance) {
  const hn::ScalableTag<double> d;
  const std::size_t lanes = hn::Lanes(d);
  const auto cx = hn::Set(d, c[0]), cy = hn::Set(d, c[1]), cz = hn::Set(d, c[2]);
  const auto hx = hn::Set(d, h[0]), hy = hn::Set(d, h[1]), hz = hn::Set(d, h[2]);
  const auto vt = hn::Set(d, tolerance), vm = hn::Set(d, kBoxMargin);
  std::size_t i = 0;
  for (; i + lanes <= count; i += lanes) {
    hn::Vec<decltype(d)> nx, ny, nz, off;
    hn::LoadInterleaved4(d, planes + 4 * i, nx, ny, nz, off);
    const auto nc = hn::Add(hn::Add(hn::Mul(nx, cx), hn::Mul(ny, cy)), hn::Mul(nz, cz));
    const auto reach = hn::Add(hn::Add(hn::Mul(hn::Abs(nx), hx), hn::Mul(hn::Abs(ny), hy)), hn::Mul(hn::Abs(nz), hz));
    const auto s = hn::Add(hn::Sub(nc, off), reach);
    const auto scale = hn::Add(hn::Add(hn::Abs(nc), reach), hn::Abs(off));
    const auto beyond = hn::Gt(hn::Add(s, hn::Mul(vm, scale)), vt);
    if (!hn::AllFalse(d, beyond)) return i + static_cast<std::size_t>(hn::FindFirstTrue(d, beyond));
  }
  for (; i < count; ++i)
    if (box_plane_beyond(planes + 4 * i, c, h, tolerance)) return i;
  return count;
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/plane_tests.h"

namespace cellwatch {

HWY_EXPORT(FirstPlaneBeyond);
HWY_EXPORT(FirstPlaneBeyondBox);

namespace {
// A box whose corners are finite (an infinite one has no centre to reach from).
bool finite_box(const Aabb& box, double c[3], double h[3]) {
  if (box.empty() || !is_finite(box.min) || !is_finite(box.max)) return false;
  const Vec3 centre = box.center(), half = 0.5 * (box.max - box.min);
  c[0] = centre.x, c[1] = centre.y, c[2] = centre.z;
  h[0] = half.x, h[1] = half.y, h[2] = half.z;
  return true;
}
}  // namespace

std::size_t first_plane_beyond_box(std::span<const Plane> planes, const Aabb& box, double tolerance) {
  double c[3], h[3];
  if (!finite_box(box, c, h) || planes.empty()) return 0;
  return HWY_DYNAMIC_DISPATCH(FirstPlaneBeyondBox)(&planes[0].normal.x, planes.size(), c, h, tolerance);
}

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

std::size_t first_plane_beyond_box(std::span<const Plane> planes, const Aabb& box, double tolerance) {
  double c[3], h[3];
  if (!finite_box(box, c, h)) return 0;
  for (std::size_t k = 0; k < planes.size(); ++k)
    if (box_plane_beyond(&planes[k].normal.x, c, h, tolerance)) return k;
  return planes.size();
}

}  // namespace reference
}  // namespace cellwatch
#endif  // HWY_ONCE
