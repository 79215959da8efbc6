// Compiled once per Highway target (foreach_target.h re-includes this file); the HWY_ONCE part at
// the end holds the dispatching entry point and the scalar reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/depth_pool.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#ifndef CELLWATCH_DEPTH_POOL_VALUE
#define CELLWATCH_DEPTH_POOL_VALUE
namespace cellwatch::pool_detail {

// What pixel (x, y) of a w x h image contributes to its block's minimum: its reading when valid
// (in [lo, hi], which excludes NaN, 0 and inf since 0 < lo <= hi < inf); +inf (nothing) for an
// isolated invalid reading when `drop` is set (all four neighbours valid, not on the border);
// else 0 (the block is invalid).
inline bool valid(float d, float lo, float hi) { return d >= lo && d <= hi; }
inline float value(const float* img, std::size_t w, std::size_t h, std::size_t x, std::size_t y, float lo, float hi,
                   bool drop) {
  const float* c = img + y * w + x;
  if (valid(*c, lo, hi)) return *c;
  const bool isolated = drop && x > 0 && x + 1 < w && y > 0 && y + 1 < h && valid(c[-1], lo, hi) &&
                        valid(c[1], lo, hi) && valid(c[-static_cast<std::ptrdiff_t>(w)], lo, hi) && valid(c[w], lo, hi);
  return isolated ? std::numeric_limits<float>::infinity() : 0.0f;
}

}  // namespace cellwatch::pool_detail
#endif

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// row[x] = the smallest pool_detail::value over rows y0 .. y0 + k - 1 of column x.
void MinOfRows(const float* img, std::size_t w, std::size_t h, std::size_t y0, int k, float lo, float hi, bool drop,
               float* row) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  const auto vlo = hn::Set(d, lo), vhi = hn::Set(d, hi);
  const auto inf = hn::Set(d, std::numeric_limits<float>::infinity());
  const auto is_valid = [&](const auto v) { return hn::And(hn::Ge(v, vlo), hn::Le(v, vhi)); };
  for (int r = 0; r < k; ++r) {
    const std::size_t y = y0 + static_cast<std::size_t>(r);
    const float* c = img + y * w;
    const bool inner = drop && y > 0 && y + 1 < h;  // rows where a reading can be isolated
    const auto put = [&](std::size_t x, float v) { row[x] = r == 0 ? v : std::min(row[x], v); };
    put(0, pool_detail::value(img, w, h, 0, y, lo, hi, drop));
    std::size_t x = 1;
    for (; x + lanes + 1 <= w; x += lanes) {
      const auto v = hn::LoadU(d, c + x);
      const auto ok = is_valid(v);
      auto out = hn::IfThenElseZero(ok, v);
      if (inner) {
        const auto around = hn::And(hn::And(is_valid(hn::LoadU(d, c + x - 1)), is_valid(hn::LoadU(d, c + x + 1))),
                                    hn::And(is_valid(hn::LoadU(d, c + x - w)), is_valid(hn::LoadU(d, c + x + w))));
        out = hn::IfThenElse(hn::AndNot(ok, around), inf, out);
      }
      hn::StoreU(r == 0 ? out : hn::Min(hn::LoadU(d, row + x), out), d, row + x);
    }
    for (; x < w; ++x) put(x, pool_detail::value(img, w, h, x, y, lo, hi, drop));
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
    HWY_DYNAMIC_DISPATCH(MinOfRows)(depth.data(), w, static_cast<std::size_t>(shape.height),
                                    static_cast<std::size_t>(v) * static_cast<std::size_t>(k), k, c.min_range,
                                    c.max_range, c.drop_isolated_invalid && k > 1, row_.data());
    // Across the block's columns: k values per output, a short scalar loop (1/k of a pass).
    const float* r = row_.data();
    for (int u = 0; u < ps.width; ++u, r += k) *o++ = *std::min_element(r, r + k);
  }
  return true;
}

namespace {

// One image row into its blocks' nearest body pixels so far, block by block (no division per
// pixel), within a block in raster order. K > 0: the block side at compile time.
template <int K>
void nearest_body_row(const float* d, const std::int32_t* i, int blocks, int k, float* best, std::int32_t* id) {
  const int side = K > 0 ? K : k;
  for (int u = 0; u < blocks; ++u, d += side, i += side) {
    float b = best[u];
    std::int32_t bi = id[u];
    for (int j = 0; j < side; ++j) {
      const bool nearer = d[j] < b && i[j] >= 0;  // NaN and +inf never win
      b = nearer ? d[j] : b;
      bi = nearer ? i[j] : bi;
    }
    best[u] = b;
    id[u] = bi;
  }
}

}  // namespace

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
      switch (k) {  // the common blocks unrolled
        case 2: nearest_body_row<2>(d, i, ps.width, 2, best, id); break;
        case 4: nearest_body_row<4>(d, i, ps.width, 4, best, id); break;
        default: nearest_body_row<0>(d, i, ps.width, k, best, id); break;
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
      float nearest = std::numeric_limits<float>::infinity();
      for (int y = v * k; y < (v + 1) * k; ++y)
        for (int x = u * k; x < (u + 1) * k; ++x)
          nearest = std::min(nearest, pool_detail::value(depth.data(), static_cast<std::size_t>(shape.width),
                                                         static_cast<std::size_t>(shape.height), static_cast<std::size_t>(x),
                                                         static_cast<std::size_t>(y), c.min_range, c.max_range,
                                                         c.drop_isolated_invalid && k > 1));
      out[static_cast<std::size_t>(v) * static_cast<std::size_t>(ps.width) + static_cast<std::size_t>(u)] = nearest;
    }
  return true;
}

}  // namespace reference
}  // namespace cellwatch
#endif  // HWY_ONCE
