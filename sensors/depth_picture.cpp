#include "sensors/depth_picture.h"

#include <algorithm>
#include <cmath>

namespace cellwatch {

void turbo(double t, uint8_t rgb[3]) {
  const double x = std::clamp(t, 0.0, 1.0);
  const double r =
      0.13572138 + x * (4.61539260 + x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
  const double g =
      0.09140261 + x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 + x * (4.27729857 + x * 2.82956604))));
  const double b =
      0.10667330 + x * (12.64194608 + x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
  const double c[3] = {r, g, b};
  for (int i = 0; i < 3; ++i) rgb[i] = static_cast<uint8_t>(std::lround(255 * std::clamp(c[i], 0.0, 1.0)));
}

bool depth_quantiles(const DepthImage& depth, double lo, double hi, double& near, double& far) {
  std::vector<float> valid;
  for (float d : depth.pixels)
    if (!std::isnan(d)) valid.push_back(d);
  if (valid.empty()) return false;
  std::sort(valid.begin(), valid.end());
  const auto at = [&](double q) { return valid[static_cast<size_t>(std::clamp(q, 0.0, 1.0) * (valid.size() - 1))]; };
  near = at(lo);
  far = at(hi);
  if (!(far > near)) far = near + 1e-3;
  return true;
}

void depth_picture(const DepthImage& depth, const IdImage* ids, const PictureOptions& o, std::vector<uint8_t>& rgb,
                   int& out_width, int& out_height) {
  const int k = std::max(1, o.scale);
  out_width = depth.width * k;
  out_height = depth.height * k;
  rgb.assign(static_cast<size_t>(out_width) * static_cast<size_t>(out_height) * 3, 0);
  const bool outline = o.outlines && ids && ids->width == depth.width && ids->height == depth.height;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      uint8_t c[3] = {0, 0, 0};
      const float d = depth.at(u, v);
      if (!std::isnan(d)) turbo(0.05 + 0.9 * std::clamp((d - o.near) / (o.far - o.near), 0.0, 1.0), c);
      // Boundaries to the right and lower neighbour, drawn on the pixel's last output column / row:
      // one thin line per boundary at any scale.
      bool right = false, down = false;
      if (outline) {
        const int32_t id = ids->at(u, v);
        right = u + 1 < depth.width && ids->at(u + 1, v) != id;
        down = v + 1 < depth.height && ids->at(u, v + 1) != id;
      }
      for (int dy = 0; dy < k; ++dy)
        for (int dx = 0; dx < k; ++dx) {
          const bool line = (right && dx == k - 1) || (down && dy == k - 1);
          uint8_t* p = &rgb[(static_cast<size_t>(v * k + dy) * out_width + static_cast<size_t>(u * k + dx)) * 3];
          for (int i = 0; i < 3; ++i) p[i] = line ? 255 : c[i];
        }
    }
  }
}

}  // namespace cellwatch
