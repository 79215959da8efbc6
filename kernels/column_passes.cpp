// Compiled once per Highway target (foreach_target.h re-includes this file); the HWY_ONCE part at
// the end holds the dispatching entry points and the scalar references.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/column_passes.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <algorithm>
#include <cstddef>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The largest ((nx x + ny y) + nz z) [- level], each value also written to out (kPlane: the
// clipper's distances; without it the support value of a refit, no subtraction and no store).
// Only a vector that held values is reduced: Highway 1.0's EMU128 MaxOfLanes starts from the
// lowest finite double, so an all -inf vector (no full vector, e.g. count 0) would give that.
template <bool kPlane>
double Dots(double nx, double ny, double nz, double level, const double* x, const double* y, const double* z,
            std::size_t count, double* out) {
  const hn::ScalableTag<double> d;
  const std::size_t lanes = hn::Lanes(d);
  constexpr double kLow = -std::numeric_limits<double>::infinity();
  auto best = hn::Set(d, kLow);
  const auto vx = hn::Set(d, nx), vy = hn::Set(d, ny), vz = hn::Set(d, nz), vl = hn::Set(d, level);
  std::size_t i = 0;
  for (; i + lanes <= count; i += lanes) {
    auto v = hn::Add(hn::Add(hn::Mul(vx, hn::LoadU(d, x + i)), hn::Mul(vy, hn::LoadU(d, y + i))),
                     hn::Mul(vz, hn::LoadU(d, z + i)));
    if constexpr (kPlane) {
      v = hn::Sub(v, vl);
      hn::StoreU(v, d, out + i);
    }
    best = hn::Max(best, v);
  }
  double result = i > 0 ? hn::GetLane(hn::MaxOfLanes(d, best)) : kLow;
  for (; i < count; ++i) {
    double v = (nx * x[i] + ny * y[i]) + nz * z[i];
    if constexpr (kPlane) {
      v -= level;
      out[i] = v;
    }
    result = std::max(result, v);
  }
  return result;
}

double LargestDot(double nx, double ny, double nz, const double* x, const double* y, const double* z, std::size_t count) {
  return Dots<false>(nx, ny, nz, 0.0, x, y, z, count, nullptr);
}

double PlaneDistances(double nx, double ny, double nz, double level, const double* x, const double* y, const double* z,
                      std::size_t count, double* out) {
  return Dots<true>(nx, ny, nz, level, x, y, z, count, out);
}

void Bounds(const double* x, const double* y, const double* z, std::size_t count, double* lo, double* hi) {
  const hn::ScalableTag<double> d;
  const std::size_t lanes = hn::Lanes(d);
  const double* c[3] = {x, y, z};
  for (int a = 0; a < 3; ++a) {
    const double* p = c[a];
    double l = p[0], h = p[0];
    std::size_t i = 0;
    if (count >= lanes) {
      auto vl = hn::LoadU(d, p), vh = vl;
      for (i = lanes; i + lanes <= count; i += lanes) {
        const auto v = hn::LoadU(d, p + i);
        vl = hn::Min(vl, v), vh = hn::Max(vh, v);
      }
      l = hn::GetLane(hn::MinOfLanes(d, vl)), h = hn::GetLane(hn::MaxOfLanes(d, vh));
    }
    for (; i < count; ++i) l = std::min(l, p[i]), h = std::max(h, p[i]);
    lo[a] = l, hi[a] = h;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/column_passes.h"

namespace cellwatch {

HWY_EXPORT(LargestDot);
HWY_EXPORT(PlaneDistances);
HWY_EXPORT(Bounds);

double largest_dot(const Vec3& n, const double* x, const double* y, const double* z, std::size_t count) {
  return HWY_DYNAMIC_DISPATCH(LargestDot)(n.x, n.y, n.z, x, y, z, count);
}

double plane_distances(const Vec3& n, double level, const double* x, const double* y, const double* z,
                       std::size_t count, double* out) {
  return HWY_DYNAMIC_DISPATCH(PlaneDistances)(n.x, n.y, n.z, level, x, y, z, count, out);
}

void column_bounds(const double* x, const double* y, const double* z, std::size_t count, Vec3& lo, Vec3& hi) {
  double l[3], h[3];
  HWY_DYNAMIC_DISPATCH(Bounds)(x, y, z, count, l, h);
  lo = {l[0], l[1], l[2]}, hi = {h[0], h[1], h[2]};
}

namespace reference {

double largest_dot(const Vec3& n, const double* x, const double* y, const double* z, std::size_t count) {
  double result = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) result = std::max(result, (n.x * x[i] + n.y * y[i]) + n.z * z[i]);
  return result;
}

double plane_distances(const Vec3& n, double level, const double* x, const double* y, const double* z,
                       std::size_t count, double* out) {
  double result = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = ((n.x * x[i] + n.y * y[i]) + n.z * z[i]) - level;
    result = std::max(result, out[i]);
  }
  return result;
}

void column_bounds(const double* x, const double* y, const double* z, std::size_t count, Vec3& lo, Vec3& hi) {
  lo = hi = {x[0], y[0], z[0]};
  for (std::size_t i = 1; i < count; ++i) {
    lo = {std::min(lo.x, x[i]), std::min(lo.y, y[i]), std::min(lo.z, z[i])};
    hi = {std::max(hi.x, x[i]), std::max(hi.y, y[i]), std::max(hi.z, z[i])};
  }
}

}  // namespace reference
}  // namespace cellwatch
#endif  // HWY_ONCE
