// Scalar references for kernels/depth_filters.h: plain loops that say what the SIMD code must
// compute. Sums run in the documented order, so results match the SIMD kernels bit for bit.
#include <cmath>

#include "kernels/depth_filters.h"

namespace cellwatch::reference {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Depth at (x, y); NaN (invalid) outside the image.
float depth_at(std::span<const float> depth, const ImageShape& shape, int x, int y) {
  if (x < 0 || y < 0 || x >= shape.width || y >= shape.height) return kNaN;
  return depth[static_cast<std::size_t>(y) * shape.width + x];
}

}  // namespace

bool rejected_pixels(std::span<const float> depth, std::span<const float> rejected, std::vector<std::uint32_t>& out) {
  if (depth.size() != rejected.size()) return false;
  out.clear();
  for (std::size_t p = 0; p < depth.size(); ++p)
    if (is_positive_finite(depth[p]) && !is_positive_finite(rejected[p])) out.push_back(static_cast<std::uint32_t>(p));
  return true;
}

bool depth_mean_3x3(std::span<const float> depth, const ImageShape& shape,
                    const DepthMeanConfig& config, std::vector<float>& out) {
  if (!prepare_output(depth, shape, out)) return false;
  for (int y = 0; y < shape.height; ++y) {
    for (int x = 0; x < shape.width; ++x) {
      const float c = depth_at(depth, shape, x, y);
      const bool centre_valid = is_positive_finite(c);
      float& result = out[static_cast<std::size_t>(y) * shape.width + x];
      result = kNaN;
      if (!centre_valid && !config.fill_invalid) continue;
      const float gate = config.gate_abs + config.gate_rel * c;
      float sum = 0;
      float count = 0;
      for (int dx = -1; dx <= 1; ++dx) {
        float column_sum = 0;
        float column_count = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          const float n = depth_at(depth, shape, x + dx, y + dy);
          if (!is_positive_finite(n)) continue;
          if (centre_valid && !(std::fabs(n - c) <= gate)) continue;
          column_sum += n;
          column_count += 1;
        }
        sum += column_sum;
        count += column_count;
      }
      if (count > 0) result = sum / count;
    }
  }
  return true;
}

bool reject_flying_pixels(std::span<const float> depth, const ImageShape& shape,
                          const FlyingPixelConfig& config, std::vector<float>& out) {
  if (!prepare_output(depth, shape, out)) return false;
  for (int y = 0; y < shape.height; ++y) {
    for (int x = 0; x < shape.width; ++x) {
      const float d = depth_at(depth, shape, x, y);
      float& result = out[static_cast<std::size_t>(y) * shape.width + x];
      result = d;
      if (!is_positive_finite(d)) continue;
      const float thr = config.jump_abs + config.jump_rel * d;
      bool nearer = false;
      bool farther = false;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          if (config.neighbourhood == Neighbourhood::k4 && dx != 0 && dy != 0) continue;
          const float n = depth_at(depth, shape, x + dx, y + dy);
          if (!is_positive_finite(n)) continue;
          nearer = nearer || n < d - thr;
          farther = farther || n > d + thr;
        }
      }
      if (nearer && farther) result = kNaN;
    }
  }
  return true;
}

}  // namespace cellwatch::reference
