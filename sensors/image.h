// Images as plain row-major buffers: pixel (u, v) is column u, row v, stored at v * width + u.
// resize() keeps the buffer's capacity, so an image reused across cycles allocates only when it
// grows beyond anything it held before.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace cellwatch {

template <class T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> pixels;

  Image() = default;
  Image(int w, int h, T fill) { resize(w, h, fill); }

  // Sets the size and every pixel to `fill` (reuses capacity).
  void resize(int w, int h, T fill) {
    width = w;
    height = h;
    pixels.assign(static_cast<size_t>(w) * static_cast<size_t>(h), fill);
  }
  void fill(T value) { pixels.assign(pixels.size(), value); }

  bool empty() const { return pixels.empty(); }
  size_t size() const { return pixels.size(); }
  size_t index(int u, int v) const {
    return static_cast<size_t>(v) * static_cast<size_t>(width) + static_cast<size_t>(u);
  }
  bool contains(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }

  T& at(int u, int v) { return pixels[index(u, v)]; }
  const T& at(int u, int v) const { return pixels[index(u, v)]; }
  T* row(int v) { return pixels.data() + index(0, v); }
  const T* row(int v) const { return pixels.data() + index(0, v); }
};

// Depth in metres, in the sensor's depth convention (radial or planar, see sensors/sensor.h);
// NaN marks an invalid pixel (no return, out of range, dropout).
using DepthImage = Image<float>;
inline constexpr float kInvalidDepth = std::numeric_limits<float>::quiet_NaN();
inline bool is_valid_depth(float d) { return !std::isnan(d); }

// Object (or robot part) id per pixel; kNoId where nothing was hit.
using IdImage = Image<int32_t>;
inline constexpr int32_t kNoId = -1;

}  // namespace cellwatch
