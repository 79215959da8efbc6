#include "kernels/segment_labels.h"

#include <algorithm>
#include <cmath>

#include "kernels/shadow_interval.h"

namespace cellwatch {

Labeller::Labeller() = default;

Labeller::Labeller(const Config& config) : config_(config) {}

bool Labeller::connected(const LabelInputs& in, std::size_t a, std::size_t b) const {
  if (!in.key.empty() && in.key[a] != in.key[b]) return false;
  constexpr auto kHidden = static_cast<std::uint8_t>(PixelClass::kHidden);
  if (!in.cls.empty() && (in.cls[a] == kHidden || in.cls[b] == kHidden)) return true;
  if (in.t.empty()) return true;
  const float ta = in.t[a];
  const float tb = in.t[b];
  return std::fabs(ta - tb) <= config_.jump_abs + config_.jump_rel * std::min(ta, tb);
}

std::int32_t Labeller::find(std::int32_t p) {
  while (parent_[p] != p) {
    parent_[p] = parent_[parent_[p]];  // path halving
    p = parent_[p];
  }
  return p;
}

void Labeller::unite(std::int32_t a, std::int32_t b) {
  a = find(a);
  b = find(b);
  // The smaller index stays root, so a root is its segment's first pixel in raster order.
  if (a < b) {
    parent_[b] = a;
  } else if (b < a) {
    parent_[a] = b;
  }
}

bool Labeller::label(const LabelInputs& in, std::vector<std::int32_t>& labels) {
  segments_.clear();
  const std::size_t n = in.shape.pixels();
  const auto optional_fits = [&](const auto& image) { return image.empty() || image.size() == n; };
  if (!fits(in.shape, in.mask) || !optional_fits(in.t) || !optional_fits(in.cls) ||
      !optional_fits(in.key) || n > static_cast<std::size_t>(INT32_MAX))
    return false;
  if (parent_.size() != n) {
    parent_.resize(n);
    segments_.reserve(n);  // every pixel can be its own segment; pages stay untouched until used
  }
  labels.resize(n);

  const std::size_t w = static_cast<std::size_t>(in.shape.width);
  for (std::size_t y = 0, p = 0; y < static_cast<std::size_t>(in.shape.height); ++y) {
    for (std::size_t x = 0; x < w; ++x, ++p) {
      if (in.mask[p] == 0) continue;
      const auto self = static_cast<std::int32_t>(p);
      parent_[p] = self;
      if (x > 0 && in.mask[p - 1] != 0 && connected(in, p, p - 1)) unite(self, self - 1);
      if (y > 0 && in.mask[p - w] != 0 && connected(in, p, p - w))
        unite(self, static_cast<std::int32_t>(p - w));
    }
  }

  for (std::size_t y = 0, p = 0; y < static_cast<std::size_t>(in.shape.height); ++y) {
    for (std::size_t x = 0; x < w; ++x, ++p) {
      if (in.mask[p] == 0) {
        labels[p] = 0;
        continue;
      }
      const std::int32_t root = find(static_cast<std::int32_t>(p));
      const int xi = static_cast<int>(x);
      const int yi = static_cast<int>(y);
      if (static_cast<std::size_t>(root) == p) {
        // First pixel of a new segment (roots precede their members in raster order).
        segments_.push_back({0, xi, yi, xi, yi, in.key.empty() ? -1 : in.key[p]});
        labels[p] = static_cast<std::int32_t>(segments_.size());
      } else {
        labels[p] = labels[root];
      }
      Segment& s = segments_[labels[p] - 1];
      ++s.pixels;
      s.x_min = std::min(s.x_min, xi);
      s.x_max = std::max(s.x_max, xi);
      s.y_max = yi;
    }
  }
  return true;
}

}  // namespace cellwatch
