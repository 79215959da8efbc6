// Which components of a labelling are *enclosed*: surrounded, across every edge of their outline,
// by pixels that bound them. Removal steps (speck removal, small holes joining a known body) may
// drop a small component only when its true extent is known to be small, and that is so only
// when every 4-neighbour outside it is evidence that the thing seen there does not continue:
// a component touching the image border is never enclosed (what lies beyond the border is
// unseen: an object entering the view shows a sliver of any width), and the caller's `bounds`
// judges each outside neighbour.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch {

// labels: 0 = background (not judged), 1..count. enclosed[c - 1] = 1 when component c touches no
// image border pixel and bounds(p, q) holds for every 4-adjacent pair of p in c and q outside c
// (background included). Allocation-free once `enclosed` has the capacity.
template <class Bounds>
void enclosed_components(std::span<const std::int32_t> labels, const ImageShape& shape, size_t count,
                         const Bounds& bounds, std::vector<unsigned char>& enclosed) {
  enclosed.assign(count, 1);
  const int w = shape.width, h = shape.height;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const size_t p = static_cast<size_t>(v) * w + u;
      const std::int32_t l = labels[p];
      if (l <= 0) continue;
      unsigned char& e = enclosed[static_cast<size_t>(l) - 1];
      if (!e) continue;
      if (u == 0 || v == 0 || u == w - 1 || v == h - 1) {
        e = 0;
        continue;
      }
      for (const size_t q : {p - 1, p + 1, p - w, p + w})
        if (labels[q] != l && !bounds(p, q)) {
          e = 0;
          break;
        }
    }
}

}  // namespace cellwatch
