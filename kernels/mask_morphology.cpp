// SIMD 3x3 morphology, compiled once per Highway target (foreach_target.h re-includes this file).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/mask_morphology.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "kernels/mask_morphology.h"
#include "kernels/stencil3x3-inl.h"

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Min (erode) or max (dilate) over the window, then clamped to 1: any nonzero value counts as set.
template <bool kErode>
struct MorphologyKernel {
  template <class D>
  HWY_INLINE hn::Vec<D> operator()(D d, const std::uint8_t* above, const std::uint8_t* row,
                                   const std::uint8_t* below) const {
    const std::uint8_t* rows[3] = {above, row, below};
    auto acc = hn::LoadU(d, row + 1);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        const auto v = hn::LoadU(d, rows[r] + c);
        acc = kErode ? hn::Min(acc, v) : hn::Max(acc, v);
      }
    }
    return hn::Min(acc, hn::Set(d, std::uint8_t{1}));
  }
};

// One pass: erode (pad = set, so outside pixels never clear a pixel) or dilate (pad = clear).
void Morph3x3(bool erode, const std::uint8_t* in, std::size_t width, std::size_t height,
              std::uint8_t* out) {
  const hn::ScalableTag<std::uint8_t> d;
  if (erode) {
    ForEachWindow3x3(d, in, width, height, std::uint8_t{1}, out, MorphologyKernel<true>{});
  } else {
    ForEachWindow3x3(d, in, width, height, std::uint8_t{0}, out, MorphologyKernel<false>{});
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cellwatch {

HWY_EXPORT(Morph3x3);

bool morphology_3x3(Morphology op, std::span<const std::uint8_t> mask, const ImageShape& shape,
                    std::vector<std::uint8_t>& scratch, std::vector<std::uint8_t>& out) {
  return detail::run_morphology(
      op, mask, shape, scratch, out, [&](bool erode, const std::uint8_t* in, std::uint8_t* result) {
        HWY_DYNAMIC_DISPATCH(Morph3x3)(erode, in, shape.width, shape.height, result);
      });
}

}  // namespace cellwatch
#endif  // HWY_ONCE
