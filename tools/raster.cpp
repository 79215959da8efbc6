#include "tools/raster.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "kernels/convex_hull_2d.h"
#include "sensors/image_io.h"

namespace cellwatch::tools {

namespace {

// The pixel index of a coordinate clamped to [-1, n] first (NaN to -1): casting a far or unset
// bound (the 1e30 of a row no edge crosses) to int is undefined.
int pixel_index(double v, int n) { return static_cast<int>(v > -1.0 ? std::min(v, static_cast<double>(n)) : -1.0); }

// 3x5 glyphs, rows top to bottom, '#' set.
struct Glyph {
  char c;
  const char* rows[5];
};
constexpr Glyph kFont[] = {
    {'a', {".#.", "#.#", "###", "#.#", "#.#"}}, {'b', {"##.", "#.#", "##.", "#.#", "##."}},
    {'c', {".##", "#..", "#..", "#..", ".##"}}, {'d', {"##.", "#.#", "#.#", "#.#", "##."}},
    {'e', {"###", "#..", "##.", "#..", "###"}}, {'f', {"###", "#..", "##.", "#..", "#.."}},
    {'g', {".##", "#..", "#.#", "#.#", ".##"}}, {'h', {"#.#", "#.#", "###", "#.#", "#.#"}},
    {'i', {"###", ".#.", ".#.", ".#.", "###"}}, {'j', {"..#", "..#", "..#", "#.#", ".#."}},
    {'k', {"#.#", "#.#", "##.", "#.#", "#.#"}}, {'l', {"#..", "#..", "#..", "#..", "###"}},
    {'m', {"#.#", "###", "###", "#.#", "#.#"}}, {'n', {"##.", "#.#", "#.#", "#.#", "#.#"}},
    {'o', {".#.", "#.#", "#.#", "#.#", ".#."}}, {'p', {"##.", "#.#", "##.", "#..", "#.."}},
    {'q', {".#.", "#.#", "#.#", "##.", ".##"}}, {'r', {"##.", "#.#", "##.", "#.#", "#.#"}},
    {'s', {".##", "#..", ".#.", "..#", "##."}}, {'t', {"###", ".#.", ".#.", ".#.", ".#."}},
    {'u', {"#.#", "#.#", "#.#", "#.#", "###"}}, {'v', {"#.#", "#.#", "#.#", "#.#", ".#."}},
    {'w', {"#.#", "#.#", "###", "###", "#.#"}}, {'x', {"#.#", "#.#", ".#.", "#.#", "#.#"}},
    {'y', {"#.#", "#.#", ".#.", ".#.", ".#."}}, {'z', {"###", "..#", ".#.", "#..", "###"}},
    {'0', {"###", "#.#", "#.#", "#.#", "###"}}, {'1', {".#.", "##.", ".#.", ".#.", "###"}},
    {'2', {"##.", "..#", ".#.", "#..", "###"}}, {'3', {"##.", "..#", ".#.", "..#", "##."}},
    {'4', {"#.#", "#.#", "###", "..#", "..#"}}, {'5', {"###", "#..", "##.", "..#", "##."}},
    {'6', {".##", "#..", "###", "#.#", "###"}}, {'7', {"###", "..#", ".#.", ".#.", ".#."}},
    {'8', {"###", "#.#", "###", "#.#", "###"}}, {'9', {"###", "#.#", "###", "..#", "##."}},
    {'.', {"...", "...", "...", "...", ".#."}}, {'-', {"...", "...", "###", "...", "..."}},
    {',', {"...", "...", "...", ".#.", "#.."}}, {'(', {".#.", "#..", "#..", "#..", ".#."}},
    {')', {".#.", "..#", "..#", "..#", ".#."}}, {':', {"...", ".#.", "...", ".#.", "..."}},
    {'/', {"..#", "..#", ".#.", "#..", "#.."}}, {'%', {"#.#", "..#", ".#.", "#..", "#.#"}},
    {'=', {"...", "###", "...", "###", "..."}}, {'+', {"...", ".#.", "###", ".#.", "..."}},
};

const Glyph* glyph(char c) {
  const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const Glyph& g : kFont)
    if (g.c == lower) return &g;
  return nullptr;
}

}  // namespace

Raster::Raster(int width, int height, const Rgb& background)
    : w_(std::max(1, width)), h_(std::max(1, height)), rgb_(static_cast<size_t>(w_) * h_ * 3) {
  for (size_t p = 0; p < rgb_.size(); ++p) rgb_[p] = static_cast<uint8_t>(background[p % 3]);
}

void Raster::blend(int x, int y, const Rgb& c, double alpha) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  uint8_t* p = &rgb_[(static_cast<size_t>(y) * w_ + x) * 3];
  for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(std::lround((1 - alpha) * p[k] + alpha * c[k]));
}

std::vector<Pixel2> Raster::hull(std::span<const Pixel2> points) const {
  std::vector<Point2> p;
  for (const auto& [x, y] : points) p.push_back({x, y});
  std::vector<int> h;
  convex_hull_2d(p, h);
  std::vector<Pixel2> poly;
  for (const int i : h) poly.push_back({p[i].x, p[i].y});
  return poly;
}

void Raster::fill_hull(std::span<const Pixel2> points, const Rgb& c, double alpha) {
  const auto poly = hull(points);
  if (poly.size() < 3) return;
  double y0 = 1e30, y1 = -1e30;
  for (const auto& [x, y] : poly) y0 = std::min(y0, y), y1 = std::max(y1, y);
  for (int y = std::max(0, pixel_index(y0, h_)); y <= std::min(h_ - 1, pixel_index(y1, h_)); ++y) {
    const double yc = y + 0.5;
    double xl = 1e30, xr = -1e30;
    for (size_t i = 0; i < poly.size(); ++i) {
      const auto [ax, ay] = poly[i];
      const auto [bx, by] = poly[(i + 1) % poly.size()];
      if ((ay <= yc) == (by <= yc)) continue;
      const double x = ax + (yc - ay) / (by - ay) * (bx - ax);
      xl = std::min(xl, x), xr = std::max(xr, x);
    }
    for (int x = std::max(0, pixel_index(xl, w_)); x <= std::min(w_ - 1, pixel_index(xr, w_)); ++x) blend(x, y, c, alpha);
  }
}

void Raster::outline_hull(std::span<const Pixel2> points, const Rgb& c) {
  const auto poly = hull(points);
  for (size_t i = 0; i < poly.size(); ++i) line(poly[i], poly[(i + 1) % poly.size()], c);
}

void Raster::line(Pixel2 a, Pixel2 b, const Rgb& c) {
  const int steps = static_cast<int>(std::max(std::fabs(b.first - a.first), std::fabs(b.second - a.second))) + 1;
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    blend(static_cast<int>(a.first + t * (b.first - a.first)), static_cast<int>(a.second + t * (b.second - a.second)), c);
  }
}

void Raster::dot(Pixel2 p, const Rgb& c, int radius) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if (dx * dx + dy * dy <= radius * radius) blend(static_cast<int>(p.first) + dx, static_cast<int>(p.second) + dy, c);
}

void Raster::rect(int x0, int y0, int x1, int y1, const Rgb& c, double alpha) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) blend(x, y, c, alpha);
}

int Raster::text_width(std::string_view s, int scale) { return static_cast<int>(s.size()) * 4 * scale; }

int Raster::text(int x, int y, std::string_view s, const Rgb& c, int scale) {
  for (size_t i = 0; i < s.size(); ++i) {
    const Glyph* g = glyph(s[i]);
    if (!g) continue;
    const int gx = x + static_cast<int>(i) * 4 * scale;
    for (int r = 0; r < 5; ++r)
      for (int k = 0; k < 3; ++k)
        if (g->rows[r][k] == '#') rect(gx + k * scale, y + r * scale, gx + (k + 1) * scale - 1, y + (r + 1) * scale - 1, c);
  }
  return text_width(s, scale);
}

void Raster::paste(const Raster& o, int x0, int y0) {
  for (int y = 0; y < o.h_; ++y)
    for (int x = 0; x < o.w_; ++x) {
      const uint8_t* p = &o.rgb_[(static_cast<size_t>(y) * o.w_ + x) * 3];
      blend(x0 + x, y0 + y, {static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2])});
    }
}

void Raster::save(const std::string& path) const { write_rgb_png(path, w_, h_, rgb_); }

}  // namespace cellwatch::tools
