// 3x3 binary morphology on uint8 masks (row-major; nonzero = set). Outputs are 0/1.
// Erosion keeps a pixel when its whole in-image 3x3 window is set; dilation sets a pixel when any
// of its in-image 3x3 window is set. Pixels outside the image take no part (so the image border
// neither erodes nor grows a mask). Open = dilate(erode(m)) removes specks and thin lines and never
// adds a pixel; close = erode(dilate(m)) fills pinholes and never removes one.
//
// The paper found a 3x3 mean on depth plus a 3x3 open on the segmentation mask worked best. Open
// removes pixels, which is only conservative where the removed pixels' space is covered some other
// way: these kernels are pure; the engine decides where to use them.
//
// SIMD (runtime dispatch) with a scalar reference in namespace `reference`; bit-identical. Kernels
// return false, and do nothing, when a buffer does not fit `shape` or an output overlaps the
// input; they never allocate once the outputs have the capacity for the image.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch {

enum class Morphology { kErode, kDilate, kOpen, kClose };

// `scratch` holds the intermediate image of open and close (unused by erode and dilate).
bool morphology_3x3(Morphology op, std::span<const std::uint8_t> mask, const ImageShape& shape,
                    std::vector<std::uint8_t>& scratch, std::vector<std::uint8_t>& out);

namespace detail {
// The op as one or two calls of pass(erode, in, out) on raw buffers of `shape`, after the checks
// every kernel makes (shared by the SIMD and the reference version).
template <class Pass>
bool run_morphology(Morphology op, std::span<const std::uint8_t> mask, const ImageShape& shape,
                    std::vector<std::uint8_t>& scratch, std::vector<std::uint8_t>& out,
                    const Pass& pass) {
  const bool two_pass = op == Morphology::kOpen || op == Morphology::kClose;
  if (two_pass && !prepare_output(mask, shape, scratch)) return false;
  if (!prepare_output(mask, shape, out)) return false;
  if (two_pass && overlaps(std::span<const std::uint8_t>(scratch), std::span<const std::uint8_t>(out)))
    return false;
  if (!two_pass) {
    pass(op == Morphology::kErode, mask.data(), out.data());
  } else {
    pass(op == Morphology::kOpen, mask.data(), scratch.data());
    pass(op == Morphology::kClose, scratch.data(), out.data());
  }
  return true;
}
}  // namespace detail

namespace reference {
bool morphology_3x3(Morphology op, std::span<const std::uint8_t> mask, const ImageShape& shape,
                    std::vector<std::uint8_t>& scratch, std::vector<std::uint8_t>& out);
}  // namespace reference

}  // namespace cellwatch
