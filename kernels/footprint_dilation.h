// Pixel-footprint dilation of near depths. A depth sensor samples each pixel at its centre ray, so
// an object that covers part of a pixel's footprint but misses its centre is invisible to that
// pixel. Taking, per pixel, the smallest near depth of its 3x3 window makes every footprint start
// no farther than any neighbour's centre sample: an object that reaches into a footprint from a
// neighbouring pixel's centre is then covered (as long as its surface is no nearer inside the
// footprint than at the nearest of the 9 centres — true for planar surfaces, whose depth is linear
// in the image, and the documented limit otherwise).
//
// Depths are in the sensor's convention, +inf = empty (nothing occupied on the ray); no NaN (+0
// and -0 count as equal: either may be returned). With keys, each output pixel takes the key of
// the window pixel whose depth it took (the centre on ties, else the first in raster order): the
// robot's link ids travel with the virtual depth.
//
// SIMD (runtime dispatch, kernels/stencil3x3-inl.h) with a scalar reference in namespace
// `reference`; identical results. The keyed version takes the minimum in SIMD and the key from
// the centre wherever the centre holds it (almost every pixel), searching the window only where
// a neighbour was nearer.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch {

// Returns false (and does nothing) when a buffer does not fit the shape or an output overlaps an
// input. Allocation-free once the outputs have the capacity.
bool dilate_footprints(std::span<const float> near, const ImageShape& shape, std::vector<float>& out);
bool dilate_footprints(std::span<const float> near, std::span<const std::int32_t> keys, const ImageShape& shape,
                       std::vector<float>& out, std::vector<std::int32_t>& keys_out);

namespace reference {
bool dilate_footprints(std::span<const float> near, const ImageShape& shape, std::vector<float>& out);
bool dilate_footprints(std::span<const float> near, std::span<const std::int32_t> keys, const ImageShape& shape,
                       std::vector<float>& out, std::vector<std::int32_t>& keys_out);
}  // namespace reference

namespace detail {
// The checks and output sizing both versions share.
bool prepare_dilation(std::span<const float> near, const ImageShape& shape, std::vector<float>& out);
bool prepare_dilation(std::span<const float> near, std::span<const std::int32_t> keys, const ImageShape& shape,
                      std::vector<float>& out, std::vector<std::int32_t>& keys_out);
}  // namespace detail

}  // namespace cellwatch
