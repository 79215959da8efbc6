// Scalar reference of kernels/footprint_dilation.h, and the checks both versions share.
#include <algorithm>

#include "kernels/footprint_dilation.h"

namespace cellwatch {

namespace {

template <bool kWithKeys>
void dilate(const float* in, const std::int32_t* keys, int w, int h, float* out, std::int32_t* keys_out) {
  for (int v = 0; v < h; ++v) {
    const int v0 = std::max(0, v - 1), v1 = std::min(h - 1, v + 1);
    for (int u = 0; u < w; ++u) {
      const int u0 = std::max(0, u - 1), u1 = std::min(w - 1, u + 1);
      const size_t c = static_cast<size_t>(v) * w + u;
      float best = in[c];
      size_t from = c;
      for (int y = v0; y <= v1; ++y) {
        const float* row = in + static_cast<size_t>(y) * w;
        for (int x = u0; x <= u1; ++x) {
          if (row[x] < best) {  // strict: the centre wins ties, then raster order
            best = row[x];
            from = static_cast<size_t>(y) * w + x;
          }
        }
      }
      out[c] = best;
      if constexpr (kWithKeys) keys_out[c] = keys[from];
    }
  }
}

}  // namespace

namespace detail {

bool prepare_dilation(std::span<const float> near, const ImageShape& shape, std::vector<float>& out) {
  if (!fits(shape, near) || overlaps(near, std::span<const float>(out.data(), out.capacity()))) return false;
  out.resize(near.size());
  return true;
}

bool prepare_dilation(std::span<const float> near, std::span<const std::int32_t> keys, const ImageShape& shape,
                      std::vector<float>& out, std::vector<std::int32_t>& keys_out) {
  if (!fits(shape, keys) || overlaps(keys, std::span<const std::int32_t>(keys_out.data(), keys_out.capacity())))
    return false;
  if (!prepare_dilation(near, shape, out)) return false;
  keys_out.resize(keys.size());
  return true;
}

}  // namespace detail

namespace reference {

bool dilate_footprints(std::span<const float> near, const ImageShape& shape, std::vector<float>& out) {
  if (!detail::prepare_dilation(near, shape, out)) return false;
  dilate<false>(near.data(), nullptr, shape.width, shape.height, out.data(), nullptr);
  return true;
}

bool dilate_footprints(std::span<const float> near, std::span<const std::int32_t> keys, const ImageShape& shape,
                       std::vector<float>& out, std::vector<std::int32_t>& keys_out) {
  if (!detail::prepare_dilation(near, keys, shape, out, keys_out)) return false;
  dilate<true>(near.data(), keys.data(), shape.width, shape.height, out.data(), keys_out.data());
  return true;
}

}  // namespace reference
}  // namespace cellwatch
