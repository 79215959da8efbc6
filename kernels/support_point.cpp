// Compiled once per Highway target (foreach_target.h re-includes this file); the HWY_ONCE part at
// the end holds the dispatching entry point and the scalar reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/support_point.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <cstddef>
#include <limits>
#include <type_traits>

#include "kernels/vec3.h"

// The kernel reads points as groups of three doubles (x, y, z).
static_assert(sizeof(cellwatch::Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<cellwatch::Vec3>);

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Per lane the largest value and the first index holding it (indices as doubles: exact below
// 2^53); then the largest over the lanes and, of the lanes holding it, the smallest index — the
// first point overall. The tail, all after, only replaces on a strictly larger value.
void Support(const double* points, std::size_t count, double ux, double uy, double uz, std::size_t* index,
             double* extent) {
  const hn::ScalableTag<double> d;
  const std::size_t lanes = hn::Lanes(d);
  const auto vx = hn::Set(d, ux), vy = hn::Set(d, uy), vz = hn::Set(d, uz);
  std::size_t best_i = 0;
  double best = (points[0] * ux + points[1] * uy) + points[2] * uz;
  std::size_t i = 0;
  if (count >= lanes) {
    auto top = hn::Set(d, -std::numeric_limits<double>::infinity());
    auto at = hn::Zero(d);
    auto idx = hn::Iota(d, 0.0);
    const auto step = hn::Set(d, static_cast<double>(lanes));
    for (; i + lanes <= count; i += lanes) {
      hn::Vec<decltype(d)> x, y, z;
      hn::LoadInterleaved3(d, points + 3 * i, x, y, z);
      const auto v = hn::Add(hn::Add(hn::Mul(x, vx), hn::Mul(y, vy)), hn::Mul(z, vz));
      const auto larger = hn::Gt(v, top);
      top = hn::IfThenElse(larger, v, top);
      at = hn::IfThenElse(larger, idx, at);
      idx = hn::Add(idx, step);
    }
    best = hn::GetLane(hn::MaxOfLanes(d, top));
    const auto first = hn::IfThenElse(hn::Eq(top, hn::Set(d, best)), at, hn::Set(d, static_cast<double>(count)));
    best_i = static_cast<std::size_t>(hn::GetLane(hn::MinOfLanes(d, first)));
  }
  for (; i < count; ++i) {
    const double* p = points + 3 * i;
    const double v = (p[0] * ux + p[1] * uy) + p[2] * uz;
    if (v > best) best = v, best_i = i;
  }
  *index = best_i;
  *extent = best;
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/support_point.h"

namespace cellwatch {

HWY_EXPORT(Support);

SupportPoint support_point(std::span<const Vec3> points, const Vec3& direction) {
  SupportPoint s;
  HWY_DYNAMIC_DISPATCH(Support)(&points[0].x, points.size(), direction.x, direction.y, direction.z, &s.index, &s.extent);
  return s;
}

namespace reference {

SupportPoint support_point(std::span<const Vec3> points, const Vec3& direction) {
  SupportPoint s{0, dot(points[0], direction)};
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double h = dot(points[i], direction);
    if (h > s.extent) s = {i, h};
  }
  return s;
}

}  // namespace reference
}  // namespace cellwatch
#endif  // HWY_ONCE
