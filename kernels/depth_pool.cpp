// Compiled once per Highway target (foreach_target.h re-includes this file); the HWY_ONCE part at
// the end holds the dispatching entry point and the scalar reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/depth_pool.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <algorithm>
#include <cstddef>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// row[x] = the smallest of rows[0..k-1][x], an invalid reading counting as 0 (valid: in
// [lo, hi], which excludes NaN, 0 and inf since 0 < lo <= hi < inf).
void MinOfRows(const float* first, std::size_t stride, int k, std::size_t width, float lo, float hi, float* row) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  const auto vlo = hn::Set(d, lo), vhi = hn::Set(d, hi);
  const auto valid = [&](const float* p) {
    const auto v = hn::LoadU(d, p);
    return hn::IfThenElseZero(hn::And(hn::Ge(v, vlo), hn::Le(v, vhi)), v);
  };
  std::size_t x = 0;
  for (; x + lanes <= width; x += lanes) {
    auto m = valid(first + x);
    for (int r = 1; r < k; ++r) m = hn::Min(m, valid(first + static_cast<std::size_t>(r) * stride + x));
    hn::StoreU(m, d, row + x);
  }
  for (; x < width; ++x) {
    float m = first[x] >= lo && first[x] <= hi ? first[x] : 0.0f;
    for (int r = 1; r < k; ++r) {
      const float v = first[static_cast<std::size_t>(r) * stride + x];
      m = std::min(m, v >= lo && v <= hi ? v : 0.0f);
    }
    row[x] = m;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "kernels/depth_pool.h"

namespace cellwatch {

HWY_EXPORT(MinOfRows);

namespace {

bool poolable(std::span<const float> depth, const ImageShape& shape, const DepthPoolConfig& c) {
  return c.block >= 1 && fits(shape, depth) && shape.width % c.block == 0 && shape.height % c.block == 0;
}

bool apart(std::span<const float> depth, const std::vector<float>& out) {
  return !overlaps(depth, std::span<const float>(out.data(), out.capacity()));
}

}  // namespace

bool DepthPooler::pool(std::span<const float> depth, const ImageShape& shape, std::vector<float>& out) {
  const DepthPoolConfig& c = config_;
  if (!poolable(depth, shape, c) || !apart(depth, out)) return false;
  const int k = c.block;
  const ImageShape ps = pooled_shape(shape, k);
  const std::size_t w = static_cast<std::size_t>(shape.width);
  out.resize(ps.pixels());
  row_.resize(w);
  float* o = out.data();
  for (int v = 0; v < ps.height; ++v) {
    HWY_DYNAMIC_DISPATCH(MinOfRows)(depth.data() + static_cast<std::size_t>(v) * k * w, w, k, w, c.min_range,
                                    c.max_range, row_.data());
    // Across the block's columns: k values per output, a short scalar loop (1/k of a pass).
    const float* r = row_.data();
    for (int u = 0; u < ps.width; ++u, r += k) *o++ = *std::min_element(r, r + k);
  }
  return true;
}

bool pool_nearest_body(std::span<const float> depth, std::span<const std::int32_t> ids, const ImageShape& shape,
                       int block, std::vector<float>& out_depth, std::vector<std::int32_t>& out_ids) {
  const int k = block;
  if (k < 1 || !fits(shape, depth) || !fits(shape, ids) || shape.width % k != 0 || shape.height % k != 0 ||
      !apart(depth, out_depth))
    return false;
  const ImageShape ps = pooled_shape(shape, k);
  const std::size_t w = static_cast<std::size_t>(shape.width);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  out_depth.assign(ps.pixels(), kInf);
  out_ids.assign(ps.pixels(), -1);
  for (int v = 0; v < ps.height; ++v) {
    float* best = out_depth.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(ps.width);
    std::int32_t* id = out_ids.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(ps.width);
    for (int y = v * k; y < (v + 1) * k; ++y) {
      const float* d = depth.data() + static_cast<std::size_t>(y) * w;
      const std::int32_t* i = ids.data() + static_cast<std::size_t>(y) * w;
      for (std::size_t x = 0; x < w; ++x) {
        const std::size_t u = x / static_cast<std::size_t>(k);
        if (d[x] < best[u] && i[x] >= 0) best[u] = d[x], id[u] = i[x];  // NaN and +inf never win
      }
    }
    for (int u = 0; u < ps.width; ++u)
      if (id[u] < 0) best[u] = std::numeric_limits<float>::quiet_NaN();
  }
  return true;
}

namespace reference {

bool pool_depth(std::span<const float> depth, const ImageShape& shape, const DepthPoolConfig& c,
                std::vector<float>& out) {
  if (!poolable(depth, shape, c) || !apart(depth, out)) return false;
  const int k = c.block;
  const ImageShape ps = pooled_shape(shape, k);
  out.assign(ps.pixels(), 0.0f);
  for (int v = 0; v < ps.height; ++v)
    for (int u = 0; u < ps.width; ++u) {
      bool any_invalid = false;
      float nearest = 0;
      for (int y = v * k; y < (v + 1) * k; ++y)
        for (int x = u * k; x < (u + 1) * k; ++x) {
          const float d = depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(shape.width) + static_cast<std::size_t>(x)];
          const bool valid = d >= c.min_range && d <= c.max_range;
          any_invalid |= !valid;
          nearest = (y == v * k && x == u * k) || d < nearest ? d : nearest;
        }
      out[static_cast<std::size_t>(v) * static_cast<std::size_t>(ps.width) + static_cast<std::size_t>(u)] =
          any_invalid ? 0.0f : nearest;
    }
  return true;
}

}  // namespace reference
}  // namespace cellwatch
#endif  // HWY_ONCE
