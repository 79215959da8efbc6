// SIMD footprint dilation, compiled once per Highway target (foreach_target.h re-includes this
// file); the HWY_ONCE part holds the dispatching entry points.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/footprint_dilation.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "kernels/footprint_dilation.h"
#include "kernels/stencil3x3-inl.h"

#include <algorithm>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

struct MinKernel {
  template <class D>
  HWY_INLINE hn::Vec<D> operator()(D d, const float* above, const float* row, const float* below) const {
    auto acc = hn::Min(hn::LoadU(d, above), hn::LoadU(d, row));
    acc = hn::Min(acc, hn::LoadU(d, below));
    for (int c = 1; c < 3; ++c) {
      acc = hn::Min(acc, hn::LoadU(d, above + c));
      acc = hn::Min(acc, hn::LoadU(d, row + c));
      acc = hn::Min(acc, hn::LoadU(d, below + c));
    }
    return acc;
  }
};

// Outside pixels read as +inf: they never lower a minimum.
void Min3x3(const float* in, std::size_t width, std::size_t height, float* out) {
  const hn::ScalableTag<float> d;
  ForEachWindow3x3(d, in, width, height, std::numeric_limits<float>::infinity(), out, MinKernel{});
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cellwatch {

HWY_EXPORT(Min3x3);

bool dilate_footprints(std::span<const float> near, const ImageShape& shape, std::vector<float>& out) {
  if (!detail::prepare_dilation(near, shape, out)) return false;
  HWY_DYNAMIC_DISPATCH(Min3x3)(near.data(), shape.width, shape.height, out.data());
  return true;
}

bool dilate_footprints(std::span<const float> near, std::span<const std::int32_t> keys, const ImageShape& shape,
                       std::vector<float>& out, std::vector<std::int32_t>& keys_out) {
  if (!detail::prepare_dilation(near, keys, shape, out, keys_out)) return false;
  HWY_DYNAMIC_DISPATCH(Min3x3)(near.data(), shape.width, shape.height, out.data());
  // The key of the first window pixel (centre, then raster order) holding the minimum: the
  // centre's unless a neighbour was strictly nearer.
  const int w = shape.width, h = shape.height;
  for (int v = 0; v < h; ++v) {
    const size_t row = static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const size_t c = row + u;
      const float best = out[c];
      if (!(best < near[c])) {
        keys_out[c] = keys[c];
        continue;
      }
      size_t from = c;
      for (int y = std::max(0, v - 1), found = 0; y <= std::min(h - 1, v + 1) && !found; ++y)
        for (int x = std::max(0, u - 1); x <= std::min(w - 1, u + 1); ++x) {
          const size_t q = static_cast<size_t>(y) * w + x;
          if (near[q] == best) {
            from = q;
            found = 1;
            break;
          }
        }
      keys_out[c] = keys[from];
    }
  }
  return true;
}

}  // namespace cellwatch
#endif  // HWY_ONCE
