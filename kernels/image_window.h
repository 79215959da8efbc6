// A rectangle of a row-major image, for steps whose result is known outside some region (the
// virtual pass: no known body away from the robot's pixels) and that therefore run on a compact
// copy of the region only: copy the rectangle out, copy a compact image back in, fill it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch {

// Half-open pixel rectangle [x0, x1) x [y0, y1).
struct ImageWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  ImageShape shape() const { return {x1 - x0, y1 - y0}; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  friend bool operator==(const ImageWindow&, const ImageWindow&) = default;
};

// The bounding rectangle of the pixels p with `in(p)`, grown by `margin` pixels on every side and
// clamped to the image; empty when no pixel is in.
template <class In>
ImageWindow bounding_window(const ImageShape& shape, int margin, const In& in) {
  const int w = shape.width, h = shape.height;
  int x0 = w, x1 = -1, y0 = -1, y1 = -1;
  for (int v = 0; v < h; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(w);
    int first = 0;
    while (first < w && !in(row + static_cast<std::size_t>(first))) ++first;
    if (first == w) continue;
    int last = w - 1;
    while (!in(row + static_cast<std::size_t>(last))) --last;
    x0 = std::min(x0, first);
    x1 = std::max(x1, last);
    if (y0 < 0) y0 = v;
    y1 = v;
  }
  if (y0 < 0) return {};
  return {std::max(0, x0 - margin), std::max(0, y0 - margin), std::min(w, x1 + 1 + margin),
          std::min(h, y1 + 1 + margin)};
}

// out = the window's pixels of `image` (width `width`), compact.
template <class T>
void copy_from_window(std::span<const T> image, int width, const ImageWindow& win, std::vector<T>& out) {
  const ImageShape s = win.shape();
  out.resize(s.pixels());
  for (int v = 0; v < s.height; ++v) {
    const auto from = image.begin() + static_cast<std::ptrdiff_t>(win.y0 + v) * width + win.x0;
    std::copy(from, from + s.width, out.begin() + static_cast<std::ptrdiff_t>(v) * s.width);
  }
}

// The window's pixels of `image` (width `width`) = the compact `part`.
template <class T>
void copy_into_window(std::span<const T> part, const ImageWindow& win, int width, std::span<T> image) {
  const ImageShape s = win.shape();
  for (int v = 0; v < s.height; ++v) {
    const auto from = part.begin() + static_cast<std::ptrdiff_t>(v) * s.width;
    std::copy(from, from + s.width, image.begin() + static_cast<std::ptrdiff_t>(win.y0 + v) * width + win.x0);
  }
}

template <class T>
void fill_window(const ImageWindow& win, int width, T value, std::span<T> image) {
  if (win.empty()) return;
  for (int v = win.y0; v < win.y1; ++v) {
    const auto row = image.begin() + static_cast<std::ptrdiff_t>(v) * width;
    std::fill(row + win.x0, row + win.x1, value);
  }
}

}  // namespace cellwatch
