#include "kernels/flying_pixel_resolution.h"

#include <algorithm>

#include "kernels/depth_filters.h"

namespace cellwatch {

bool resolve_flying_pixels(std::span<const float> depth, const ImageShape& shape, std::vector<float>& rejected,
                           std::vector<std::uint32_t>& kept) {
  const size_t n = shape.pixels();
  if (depth.size() != n || rejected.size() != n) return false;
  const auto valid = [&](size_t p) { return is_positive_finite(depth[p]); };
  // `kept` first lists every rejected pixel (NaN marks them; an invalid raw pixel takes no part),
  // then, compacted in place, those that keep their reading.
  kept.reserve(n);  // every pixel may be one: push_back never allocates after the first image
  rejected_pixels(depth, rejected, kept);
  // The bound, the most each valid pixel can become, is kept in `rejected` itself (no copy of the
  // image): a pixel that was not rejected holds its reading there already and stays what it is; a
  // rejected one becomes at most the farthest valid depth of its window (itself included) and,
  // once decided, exactly its result.
  std::vector<float>& bound = rejected;
  for (const std::uint32_t p : kept) {
    bound[p] = depth[p];
    any_in_window_3x3(shape, p, [&](size_t q) {
      if (valid(q)) bound[p] = std::max(bound[p], depth[q]);
      return false;
    });
  }
  // In raster order; each decision uses the others' bounds, so it holds whatever they decide. A
  // pixel q is free to move when every window around it holds another valid pixel ending no
  // farther than q's reading.
  size_t keeping = 0;
  for (const std::uint32_t q : kept) {
    const float dq = depth[q];
    const bool free_to_move = !any_in_window_3x3(shape, q, [&](size_t r) {
      return !any_in_window_3x3(shape, r, [&](size_t p) { return p != q && valid(p) && bound[p] <= dq; });
    });
    bound[q] = free_to_move ? bound[q] : dq;
    if (!free_to_move) kept[keeping++] = q;
  }
  kept.resize(keeping);
  return true;
}

}  // namespace cellwatch
