// Min-pooling of a depth image into k x k pixel blocks: the image a k-times coarser camera at the
// same pose would deliver if each of its pixels read the nearest reading of its block. The engine
// watches a high-resolution sensor this way when asked (EngineConfig::pool): every later step of
// the cycle then costs what it costs at the coarse resolution.
//
// Why it is conservative: the coarse pixel's footprint is the union of its block's footprints
// (Sensor::pooled), and its reading is no farther than any of theirs, so its shadow (the
// footprint's pyramid beyond the reading) holds every block pixel's shadow. A block with any
// invalid reading (NaN, <= 0, inf, outside [min_range, max_range]: what shadow_intervals treats as
// unknown) reads 0 (invalid), so its whole in-box ray counts as occupied, as that pixel's did.
// What it costs: the detection capability (3 footprints in every sensor) is then counted in
// blocks, and a block's near surface is its nearest pixel's.
//
// SIMD (runtime dispatch, kernels/simd_targets.h) for the rows, with a scalar reference giving the
// same floats (a min of the same values, kernels/depth_pool.cpp's pool_detail::value); the kernel returns false, and does nothing, when k < 1 or
// the shape is not a multiple of k or the buffer does not fit it. Allocation-free once `out`
// (and the pooler's row) have the capacity for the image.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch {

struct DepthPoolConfig {
  int block = 1;  // k, pixels per side of a block
  float min_range = 0, max_range = 0;  // valid readings, in the image's convention (0 < min < max)
  // With k >= 2: an invalid reading whose four neighbours are valid (not on the image border) is
  // left out of its block instead of making it invalid. That is what speck removal does at the
  // camera's resolution (a one-pixel component that every neighbouring ray saw past; its
  // footprint is covered by its neighbours' dilation, and in the block by the block's nearest
  // reading, which includes at least two of those neighbours).
  bool drop_isolated_invalid = false;
};

// The pooled image's shape: each side divided by k (meaningful when pooling succeeds).
inline ImageShape pooled_shape(const ImageShape& shape, int block) {
  return block < 1 ? ImageShape{} : ImageShape{shape.width / block, shape.height / block};
}

class DepthPooler {
 public:
  using Config = DepthPoolConfig;
  explicit DepthPooler(const Config& config) : config_(config) {}

  // out: pooled_shape(shape, k) pixels, row-major.
  bool pool(std::span<const float> depth, const ImageShape& shape, std::vector<float>& out);

  const Config& config() const { return config_; }

 private:
  Config config_;
  std::vector<float> row_;  // one image row: the minimum over a block row's k rows
};

// The virtual (known-body) image pooled alike: a block reads its nearest body pixel (finite depth)
// and that pixel's id (at a tie the first in raster order), NaN and id -1 where none of its pixels
// shows a body. Real and virtual blocks then compare as their pixels did: both read the nearest
// point their rays meet. The cost, as for the pixels' footprint dilation: a block at a body's
// silhouette is the body's (its known hull covers the block's footprint), so the band in which a
// known body may hide something is counted in blocks. Scalar (ids and a compare per pixel); false,
// with nothing done, for the same shapes DepthPooler refuses or images that do not fit.
bool pool_nearest_body(std::span<const float> depth, std::span<const std::int32_t> ids, const ImageShape& shape,
                       int block, std::vector<float>& out_depth, std::vector<std::int32_t>& out_ids);

namespace reference {
bool pool_depth(std::span<const float> depth, const ImageShape& shape, const DepthPoolConfig& config,
                std::vector<float>& out);
}  // namespace reference

}  // namespace cellwatch
