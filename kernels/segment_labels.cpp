#include "kernels/segment_labels.h"

#include <algorithm>
#include <cmath>

#include "kernels/shadow_interval.h"

namespace cellwatch {

Labeller::Labeller() = default;

Labeller::Labeller(const Config& config) : config_(config) {}

namespace {

// On raw pointers: the loops below then keep the forest's address in a register.
std::int32_t find_root(std::int32_t* parent, std::int32_t p) {
  while (parent[p] != p) {
    parent[p] = parent[parent[p]];  // path halving
    p = parent[p];
  }
  return p;
}

// The adjacency rule of segment_labels.h, compiled per combination of given images so that the
// per-pixel test has no checks for absent ones.
template <bool kT, bool kCls, bool kKey>
struct Adjacency {
  const LabelInputs& in;
  float jump_abs, jump_rel;

  bool operator()(std::size_t a, std::size_t b) const {
    if (kKey && in.key[a] != in.key[b]) return false;
    if (kKey && in.join_keys && in.key[a] >= 0) return true;
    constexpr auto kHidden = static_cast<std::uint8_t>(PixelClass::kHidden);
    if (kCls && (in.cls[a] == kHidden || in.cls[b] == kHidden)) return true;
    if (!kT) return true;
    return depth_continuous(in.t[a], in.t[b], jump_abs, jump_rel) ||
           (!in.t_also.empty() && depth_continuous(in.t_also[a], in.t_also[b], jump_abs, jump_rel));
  }
};

}  // namespace

template <class Adjacent>
void Labeller::link(const LabelInputs& in, const Adjacent& adjacent) {
  const std::size_t w = static_cast<std::size_t>(in.shape.width);
  const std::size_t h = static_cast<std::size_t>(in.shape.height);
  std::int32_t* parent = parent_.data();
  for (std::size_t y = 0, p = 0; y < h; ++y) {
    std::int32_t root = -1;  // root of the previous pixel's tree (kept exact across unions)
    for (std::size_t x = 0; x < w; ++x, ++p) {
      if (in.mask[p] == 0) continue;
      const auto self = static_cast<std::int32_t>(p);
      if (!(x > 0 && in.mask[p - 1] != 0 && adjacent(p, p - 1))) root = self;
      parent[p] = root;
      if (y > 0 && in.mask[p - w] != 0 && adjacent(p, p - w)) {
        // The smaller index stays root, so a root is its segment's first pixel in raster order.
        const std::int32_t up = find_root(parent, static_cast<std::int32_t>(p - w));
        if (up < root) {
          parent[root] = up;
          root = up;
        } else if (root < up) {
          parent[up] = root;
        }
      }
    }
  }
}

bool Labeller::label(const LabelInputs& in, std::vector<std::int32_t>& labels) {
  segments_.clear();
  const std::size_t n = in.shape.pixels();
  const auto optional_fits = [&](const auto& image) { return image.empty() || image.size() == n; };
  if (!fits(in.shape, in.mask) || !optional_fits(in.t) || !optional_fits(in.cls) ||
      !optional_fits(in.key) || !optional_fits(in.t_also) || n > static_cast<std::size_t>(INT32_MAX))
    return false;
  if (parent_.size() != n) {
    parent_.resize(n);
    segments_.reserve(n);  // every pixel can be its own segment; pages stay untouched until used
    raster_runs_.reserve(n);
    run_label_.reserve(n);
    runs_.reserve(n);
    run_begin_.reserve(n + 2);
  }
  raster_runs_.clear();
  run_label_.clear();
  labels.resize(n);

  const float a = config_.jump_abs;
  const float b = config_.jump_rel;
  const int variant = (in.t.empty() ? 0 : 1) | (in.cls.empty() ? 0 : 2) | (in.key.empty() ? 0 : 4);
  switch (variant) {
    case 0: link(in, Adjacency<false, false, false>{in, a, b}); break;
    case 1: link(in, Adjacency<true, false, false>{in, a, b}); break;
    case 2: link(in, Adjacency<false, true, false>{in, a, b}); break;
    case 3: link(in, Adjacency<true, true, false>{in, a, b}); break;
    case 4: link(in, Adjacency<false, false, true>{in, a, b}); break;
    case 5: link(in, Adjacency<true, false, true>{in, a, b}); break;
    case 6: link(in, Adjacency<false, true, true>{in, a, b}); break;
    default: link(in, Adjacency<true, true, true>{in, a, b}); break;
  }

  // Raster order resolves every pixel from its parent, which precedes it (parent_[p] <= p) and is
  // already labelled; roots (parent_[p] == p) are the first pixels of new segments. Statistics
  // are added per run of equal labels within a row.
  const auto add_run = [&](std::int32_t label, int x_first, int x_last, int y) {
    if (label == 0) return;
    raster_runs_.push_back({y, x_first, x_last});
    run_label_.push_back(label);
    Segment& s = segments_[label - 1];
    s.pixels += x_last - x_first + 1;
    s.x_min = std::min(s.x_min, x_first);
    s.x_max = std::max(s.x_max, x_last);
    s.y_max = y;
  };
  const int w = in.shape.width;
  const std::int32_t* parent = parent_.data();
  std::int32_t* label_of = labels.data();
  for (int y = 0, p = 0; y < in.shape.height; ++y) {
    std::int32_t run_label = 0;
    int run_first = 0;
    for (int x = 0; x < w; ++x, ++p) {
      std::int32_t label = 0;
      if (in.mask[p] != 0) {
        if (parent[p] == p) {
          segments_.push_back({0, x, y, x, y, in.key.empty() ? -1 : in.key[p]});
          label = static_cast<std::int32_t>(segments_.size());
        } else {
          label = label_of[parent[p]];
        }
      }
      label_of[p] = label;
      if (label != run_label) {
        add_run(run_label, run_first, x - 1, y);
        run_label = label;
        run_first = x;
      }
    }
    add_run(run_label, run_first, w - 1, y);
  }
  // Counting sort of the runs by segment (stable: raster order within each). Afterwards
  // run_begin_[l] is where segment l's runs end and segment l + 1's begin.
  run_begin_.assign(segments_.size() + 2, 0);
  for (const std::int32_t l : run_label_) ++run_begin_[static_cast<std::size_t>(l) + 1];
  for (std::size_t s = 1; s < run_begin_.size(); ++s) run_begin_[s] += run_begin_[s - 1];
  runs_.resize(raster_runs_.size());
  for (std::size_t r = 0; r < raster_runs_.size(); ++r)
    runs_[static_cast<std::size_t>(run_begin_[static_cast<std::size_t>(run_label_[r])]++)] = raster_runs_[r];
  return true;
}

void depth_component_starts(std::span<const float> depth, const ImageShape& shape, float lo, float hi, float jump_abs,
                            float jump_rel, std::vector<std::uint8_t>& starts) {
  const std::size_t w = static_cast<std::size_t>(shape.width), h = static_cast<std::size_t>(shape.height);
  starts.resize(w * h);
  if (w == 0) return;
  for (std::size_t y = 0; y < h; ++y) {
    const float* row = depth.data() + y * w;
    std::uint8_t* out = starts.data() + y * w;
    if (y == 0) {
      out[0] = 1;
      for (std::size_t x = 1; x < w; ++x) out[x] = !readings_joined(row[x], row[x - 1], lo, hi, jump_abs, jump_rel);
      continue;
    }
    const float* up = row - w;
    out[0] = !readings_joined(row[0], up[0], lo, hi, jump_abs, jump_rel);
    for (std::size_t x = 1; x < w; ++x) {
      const bool left = readings_joined(row[x], row[x - 1], lo, hi, jump_abs, jump_rel);
      const bool above = readings_joined(row[x], up[x], lo, hi, jump_abs, jump_rel);
      out[x] = !(left | above);
    }
  }
}

}  // namespace cellwatch
