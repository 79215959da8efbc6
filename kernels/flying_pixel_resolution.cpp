#include "kernels/flying_pixel_resolution.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/depth_filters.h"

namespace cellwatch {

bool resolve_flying_pixels(std::span<const float> depth, const ImageShape& shape, std::vector<float>& rejected,
                           std::vector<float>& bound) {
  const size_t n = shape.pixels();
  if (depth.size() != n || rejected.size() != n) return false;
  bound.resize(n);
  const int w = shape.width, h = shape.height;
  const auto index = [w](int x, int y) { return static_cast<size_t>(y) * w + x; };
  const auto valid = [&](size_t p) { return is_positive_finite(depth[p]); };
  // bound: the most each pixel can become. A kept pixel stays what it is; a rejected one becomes at
  // most the farthest valid depth of its window (itself included) and, once decided, exactly its
  // result. NaN: invalid (it takes no part).
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const size_t p = index(u, v);
      bound[p] = depth[p];
      if (!valid(p) || is_positive_finite(rejected[p])) continue;
      float f = depth[p];
      for (int y = std::max(0, v - 1); y <= std::min(h - 1, v + 1); ++y)
        for (int x = std::max(0, u - 1); x <= std::min(w - 1, u + 1); ++x)
          if (valid(index(x, y))) f = std::max(f, depth[index(x, y)]);
      bound[p] = f;
    }
  // Does the window around (rx, ry) hold a valid pixel other than q that ends no farther than dq?
  const auto covered_without = [&](int qx, int qy, float dq, int rx, int ry) {
    for (int y = std::max(0, ry - 1); y <= std::min(h - 1, ry + 1); ++y)
      for (int x = std::max(0, rx - 1); x <= std::min(w - 1, rx + 1); ++x) {
        const size_t p = index(x, y);
        if ((x != qx || y != qy) && valid(p) && bound[p] <= dq) return true;
      }
    return false;
  };
  // In raster order; each decision uses the others' bounds, so it holds whatever they decide.
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const size_t q = index(u, v);
      if (!valid(q) || is_positive_finite(rejected[q])) continue;
      bool free_to_move = true;
      for (int y = std::max(0, v - 1); y <= std::min(h - 1, v + 1) && free_to_move; ++y)
        for (int x = std::max(0, u - 1); x <= std::min(w - 1, u + 1) && free_to_move; ++x)
          free_to_move = covered_without(u, v, depth[q], x, y);
      rejected[q] = free_to_move ? bound[q] : depth[q];
      bound[q] = rejected[q];
    }
  return true;
}

}  // namespace cellwatch
