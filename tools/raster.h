// An RGB picture drawn in pixel coordinates: filled convex polygons, lines, dots, rectangles and
// text in a built-in 3x5 pixel font (scaled), written as PNG. What `picture` and `explain` draw with.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cellwatch::tools {

using Rgb = std::array<double, 3>;
using Pixel2 = std::pair<double, double>;  // x right, y down, in pixels

class Raster {
 public:
  Raster(int width, int height, const Rgb& background = {255, 255, 255});
  int width() const { return w_; }
  int height() const { return h_; }

  // Blends colour c into pixel (x, y) with weight alpha; outside the picture: nothing.
  void blend(int x, int y, const Rgb& c, double alpha = 1);
  // Fills the convex hull of the points, blended with alpha.
  void fill_hull(std::span<const Pixel2> points, const Rgb& c, double alpha);
  // The outline of the convex hull of the points.
  void outline_hull(std::span<const Pixel2> points, const Rgb& c);
  void line(Pixel2 a, Pixel2 b, const Rgb& c);
  void dot(Pixel2 p, const Rgb& c, int radius);
  void rect(int x0, int y0, int x1, int y1, const Rgb& c, double alpha = 1);  // inclusive corners
  // Text with its top-left corner at (x, y), each font pixel `scale` pixels; returns its width.
  // Letters are drawn as capitals; characters the font lacks are left blank.
  int text(int x, int y, std::string_view s, const Rgb& c, int scale = 2);
  static int text_width(std::string_view s, int scale = 2);
  static int text_height(int scale = 2) { return 5 * scale; }

  // Copies another raster in with its top-left corner at (x, y).
  void paste(const Raster& other, int x, int y);
  void save(const std::string& path) const;  // throws ConfigError when it cannot be written

 private:
  std::vector<Pixel2> hull(std::span<const Pixel2> points) const;
  int w_, h_;
  std::vector<uint8_t> rgb_;
};

}  // namespace cellwatch::tools
