// Per-pixel filters on depth images: row-major float metres, invalid pixels are anything that is
// not finite and positive (NaN, 0, negative, inf). Apply flying-pixel rejection to the raw image
// first, then the mean: the mean smears a mixed pixel into its neighbours.
//
// Each kernel has a SIMD version (runtime dispatch, kernels/simd_targets.h) and a scalar reference
// in namespace `reference` with the same signature; they agree bit for bit on every target.
// Kernels return false, and do nothing, when a buffer does not fit `shape` or `out` overlaps the
// input. They never allocate once `out` has the capacity for the image.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch {

// What the filters count as a measurement. (sensors/image.h's is_valid_depth only rejects NaN, the
// simulated sensors' marker; real images also carry 0 or inf for "no return".)
inline bool is_positive_finite(float d) {
  return d > 0 && d < std::numeric_limits<float>::infinity();
}

// 3x3 masked mean. A valid pixel becomes the mean of the valid pixels of its 3x3 window (itself
// included; neighbours outside the image do not exist). An invalid pixel stays invalid (NaN)
// unless `fill_invalid`: then it becomes the mean of its valid neighbours (NaN if none), which
// invents data and is off by default.
// Range gate (edge-preserving mean): a neighbour n of a valid centre c only counts when
// |n - c| <= gate_abs + gate_rel * c. The default gate (infinite) is the paper's plain mean. A
// plain mean moves pixels on a depth edge towards the far side (a foreground pixel next to the
// background gets a depth behind the real surface): downstream, the space between the real
// surface and the pulled depth then counts as seen through. The engine's noise margin must cover
// how far the mean can move a depth: with a gate, the result for a valid centre c lies within
// [c - gate, c + gate]; without one, it is unbounded at depth edges.
// Summation order (fixed, so that every target rounds alike): per window column, top + centre +
// bottom; then left + middle + right column; then one division by the count.
struct DepthMeanConfig {
  bool fill_invalid = false;
  float gate_abs = std::numeric_limits<float>::infinity();  // metres, >= 0
  float gate_rel = 0;                                       // per metre of depth, >= 0
};
bool depth_mean_3x3(std::span<const float> depth, const ImageShape& shape,
                    const DepthMeanConfig& config, std::vector<float>& out);

// Flying (mixed) pixel rejection: ToF pixels on a depth edge mix both surfaces and report a depth
// in between, a ghost point in free space. Rule: a valid pixel of depth d is rejected (set to NaN)
// when, with thr = jump_abs + jump_rel * d, some valid neighbour is nearer than d - thr AND some
// valid neighbour is farther than d + thr, i.e. the pixel lies between the two sides of an edge
// instead of on either side. Neighbours are the 8 (or 4) adjacent in-image pixels; invalid
// neighbours take no part. Every other pixel is copied unchanged (invalid ones included).
// Rejection is the conservative direction downstream (an invalid pixel's whole ray counts as
// occupied), so thresholds that err low are safe; too-high thresholds leave ghost points.
enum class Neighbourhood { k4, k8 };
struct FlyingPixelConfig {
  float jump_abs = 0.05f;  // metres, >= 0
  float jump_rel = 0.01f;  // per metre of depth, >= 0
  Neighbourhood neighbourhood = Neighbourhood::k8;
};
bool reject_flying_pixels(std::span<const float> depth, const ImageShape& shape,
                          const FlyingPixelConfig& config, std::vector<float>& out);

// The pixels a rejection made invalid: valid in `depth` (is_positive_finite) and not in
// `rejected`, appended to `out` (cleared first) in raster order — the flying-pixel resolution's
// list. SIMD over the pixels (a vector of pixels without one costs one test); false, with `out`
// untouched, when the two images differ in size. Allocation-free once `out` holds that many.
bool rejected_pixels(std::span<const float> depth, std::span<const float> rejected, std::vector<std::uint32_t>& out);

namespace reference {
bool rejected_pixels(std::span<const float> depth, std::span<const float> rejected, std::vector<std::uint32_t>& out);
bool depth_mean_3x3(std::span<const float> depth, const ImageShape& shape,
                    const DepthMeanConfig& config, std::vector<float>& out);
bool reject_flying_pixels(std::span<const float> depth, const ImageShape& shape,
                          const FlyingPixelConfig& config, std::vector<float>& out);
}  // namespace reference

}  // namespace cellwatch
