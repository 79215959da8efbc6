// Per-target driver for 3x3 image stencils (Highway "-inl" header: include it after
// foreach_target.h, inside no namespace; it re-opens cellwatch::HWY_NAMESPACE for each target).
//
// ForEachWindow3x3 hands a kernel, for each run of Lanes(d) output pixels of a row, three row
// pointers (above, on and below the row) that point at the column left of the run, so that
// LoadU(d, row + c) for c = 0, 1, 2 gives the left, centre and right neighbours of every lane.
// Neighbours outside the image read as `pad`. Interior runs read the image directly; runs at the
// image border (and the last, partial run of a row) read a small padded copy, so the kernel's own
// code is the only arithmetic for every pixel: no scalar tail that could round differently.

#if defined(CELLWATCH_KERNELS_STENCIL3X3_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef CELLWATCH_KERNELS_STENCIL3X3_INL_H_
#undef CELLWATCH_KERNELS_STENCIL3X3_INL_H_
#else
#define CELLWATCH_KERNELS_STENCIL3X3_INL_H_
#endif

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Kernel: `hn::Vec<D> operator()(D d, const T* above, const T* row, const T* below) const`.
template <class D, class Kernel, typename T = hn::TFromD<D>>
HWY_INLINE void ForEachWindow3x3(D d, const T* HWY_RESTRICT in, std::size_t width,
                                 std::size_t height, T pad, T* HWY_RESTRICT out,
                                 const Kernel& kernel) {
  const std::size_t lanes = hn::Lanes(d);
  constexpr std::size_t kStride = HWY_LANES(T) + 2;
  HWY_ALIGN T block[3 * kStride];
  HWY_ALIGN T tail[HWY_LANES(T)];

  for (std::size_t y = 0; y < height; ++y) {
    const T* rows[3] = {y > 0 ? in + (y - 1) * width : nullptr, in + y * width,
                        y + 1 < height ? in + (y + 1) * width : nullptr};
    const bool inner_row = rows[0] != nullptr && rows[2] != nullptr;
    T* out_row = out + y * width;
    for (std::size_t x = 0; x < width; x += lanes) {
      if (inner_row && x >= 1 && x + lanes + 1 <= width) {
        hn::StoreU(kernel(d, rows[0] + x - 1, rows[1] + x - 1, rows[2] + x - 1), d, out_row + x);
        continue;
      }
      // Border run: copy columns x-1 .. x+lanes of the three rows, padding outside the image.
      // block[j] holds image column x - 1 + j; columns first .. first + count - 1 are in the image.
      const std::size_t first = x == 0 ? 1 : 0;
      const std::size_t count = std::min(lanes + 2 - first, width - (x + first - 1));
      for (std::size_t r = 0; r < 3; ++r) {
        T* b = block + r * kStride;
        std::fill(b, b + lanes + 2, pad);
        if (rows[r] != nullptr) std::memcpy(b + first, rows[r] + x + first - 1, count * sizeof(T));
      }
      const auto v = kernel(d, block, block + kStride, block + 2 * kStride);
      const std::size_t n = width - x < lanes ? width - x : lanes;
      if (n == lanes) {
        hn::StoreU(v, d, out_row + x);
      } else {
        hn::Store(v, d, tail);
        std::memcpy(out_row + x, tail, n * sizeof(T));
      }
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#endif  // include guard toggle
