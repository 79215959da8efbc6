// Which small components of an image are *enclosed*: surrounded, across every edge of their
// outline, by pixels that bound them. Removal steps (speck removal, small holes joining a known
// body) may drop a small component only when its true extent is known to be small, and that is so
// only when every 4-neighbour outside it is evidence that the thing seen there does not continue:
// a component touching the image border is never enclosed (what lies beyond the border is
// unseen: an object entering the view shows a sliver of any width), and the caller's `bounds`
// judges each outside neighbour.
//
// Only components of fewer than `limit` pixels are wanted, so no image-wide labelling is needed:
// a component's first pixel in raster order is connected neither to its left nor to its upper
// neighbour, and a flood fill from each such pixel that stops at `limit` pixels finds every small
// component exactly once (from its first pixel) at a cost of one pass with two connection tests
// per pixel. The components are those of a labelling with the same connection rule
// (kernels/segment_labels.h); tests/kernels/enclosed_components_test.cpp checks that against it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch {

// Components of the pixels p with in(p), 4-adjacent pixels p, q joined when connected(p, q)
// (symmetric). For every component of fewer than `limit` pixels that touches no image border
// pixel and for which bounds(p, q) holds for every 4-adjacent pair of p inside and q outside
// (q with or without in(q)), calls enclosed(pixels) once, pixels in the order found (the first
// is the component's first in raster order). Visits happen in raster order of those first pixels;
// the callback may edit what the predicates read only for pixels of the component it is given
// and only where that changes no other component's judgement (pixels of two components are never
// 4-adjacent). `found` is scratch (allocation-free once it holds `limit` entries). Cost per flood
// fill O(limit^2): meant for small limits (speck sizes). `starts` (optional, one byte per pixel):
// 0 where a pixel is known to be joined to its left or upper neighbour (not a component's first
// pixel, e.g. from depth_component_starts); those pixels are skipped without a test.
template <class In, class Connected, class Bounds, class Enclosed>
void small_enclosed_components(const ImageShape& shape, int limit, const In& in, const Connected& connected,
                               const Bounds& bounds, std::vector<std::size_t>& found, const Enclosed& enclosed,
                               std::span<const std::uint8_t> starts = {}) {
  if (limit <= 1) return;
  const std::size_t w = static_cast<std::size_t>(shape.width), h = static_cast<std::size_t>(shape.height);
  const auto limit_size = static_cast<std::size_t>(limit);
  found.reserve(limit_size);
  const auto member = [&](std::size_t q) { return std::find(found.begin(), found.end(), q) != found.end(); };
  for (std::size_t y = 0, p = 0; y < h; ++y)
    for (std::size_t x = 0; x < w; ++x, ++p) {
      if (!starts.empty() && starts[p] == 0) continue;
      if (!in(p)) continue;
      if (x > 0 && in(p - 1) && connected(p, p - 1)) continue;
      if (y > 0 && in(p - w) && connected(p, p - w)) continue;
      // Flood fill from p, at most limit - 1 pixels.
      found.clear();
      found.push_back(p);
      bool small = true;
      for (std::size_t i = 0; i < found.size() && small; ++i) {
        const std::size_t a = found[i], ax = a % w, ay = a / w;
        const std::size_t next[4] = {ax > 0 ? a - 1 : a, ax + 1 < w ? a + 1 : a, ay > 0 ? a - w : a,
                                     ay + 1 < h ? a + w : a};
        for (const std::size_t q : next) {
          if (q == a || !in(q) || member(q) || !connected(a, q)) continue;
          if (found.size() + 1 >= limit_size) {
            small = false;
            break;
          }
          found.push_back(q);
        }
      }
      // Another pixel of the component nearer the raster start: it was (or will be) found from there.
      if (!small || *std::min_element(found.begin(), found.end()) != p) continue;
      bool closed = true;
      for (std::size_t i = 0; i < found.size() && closed; ++i) {
        const std::size_t a = found[i], ax = a % w, ay = a / w;
        if (ax == 0 || ay == 0 || ax + 1 == w || ay + 1 == h) {
          closed = false;
          break;
        }
        for (const std::size_t q : {a - 1, a + 1, a - w, a + w})
          if (!member(q) && !bounds(a, q)) {
            closed = false;
            break;
          }
      }
      if (closed) enclosed(std::span<const std::size_t>(found));
    }
}

}  // namespace cellwatch
