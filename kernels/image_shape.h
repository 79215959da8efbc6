// Size of a row-major image (pixel (x, y) at index y * width + x) and the size checks every image
// kernel makes before touching its buffers.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace cellwatch {

struct ImageShape {
  int width = 0;
  int height = 0;

  bool valid() const { return width >= 0 && height >= 0; }
  std::size_t pixels() const {
    return valid() ? static_cast<std::size_t>(width) * static_cast<std::size_t>(height) : 0;
  }
  friend bool operator==(const ImageShape&, const ImageShape&) = default;
};

// Calls visit(q) for every pixel q of the 3x3 window around pixel p (p included), clipped to the
// image, in raster order, until visit returns true; returns whether one did. The scalar passes
// that look at a few pixels' windows (flying-pixel resolution) share this one clipping.
template <class Visit>
bool any_in_window_3x3(const ImageShape& shape, std::size_t p, const Visit& visit) {
  const std::size_t w = static_cast<std::size_t>(shape.width), h = static_cast<std::size_t>(shape.height);
  const std::size_t u = p % w, v = p / w;
  const std::size_t x0 = u > 0 ? u - 1 : 0, x1 = u + 1 < w ? u + 1 : u;
  const std::size_t y0 = v > 0 ? v - 1 : 0, y1 = v + 1 < h ? v + 1 : v;
  for (std::size_t y = y0; y <= y1; ++y)
    for (std::size_t x = x0; x <= x1; ++x)
      if (visit(y * w + x)) return true;
  return false;
}

// True when `buffer` holds exactly one element per pixel of `shape`.
template <class T>
bool fits(const ImageShape& shape, std::span<const T> buffer) {
  return shape.valid() && buffer.size() == shape.pixels();
}

// True when the two buffers share memory: kernels that read neighbours cannot write in place.
template <class A, class B>
bool overlaps(std::span<const A> a, std::span<const B> b) {
  if (a.empty() || b.empty()) return false;
  const std::less<const void*> before;
  const void* a_end = a.data() + a.size();
  const void* b_end = b.data() + b.size();
  return before(a.data(), b_end) && before(b.data(), a_end);
}

// The common prologue of an image kernel: `in` fits `shape`, `out` does not share its memory, and
// `out` gets one element per pixel (reusing its capacity). False means: bad input, nothing done.
template <class In, class Out>
bool prepare_output(std::span<const In> in, const ImageShape& shape, std::vector<Out>& out) {
  if (!fits(shape, in) || overlaps(in, std::span<const Out>(out.data(), out.capacity()))) return false;
  out.resize(shape.pixels());
  return true;
}

}  // namespace cellwatch
