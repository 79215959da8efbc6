// Connected-component labelling of a segmentation mask with a depth-continuity rule (step A2:
// segments of in-box pixels). Scalar union-find: labelling is branchy and not worth SIMD.
//
// Two 4-adjacent pixels a, b are connected when both are in the mask (nonzero) and
//   - they have the same key (when a key image is given; e.g. the robot link id of a virtual
//     image, -1 for none; pixels with different keys are never connected), and
//   - either is PixelClass::kHidden (when a class image is given: an unknown ray joins whatever
//     occludes it), or |t(a) - t(b)| <= jump_abs + jump_rel * min(t(a), t(b)) (when a t image is
//     given: t is the ray parameter where the pixel's occupied interval starts, t_near), or the
//     same holds for their values in t_also (when given). Non-finite t never passes this test.
// With join_keys, two 4-adjacent pixels of the same key >= 0 are connected whatever their t
// (negative keys follow the rules above).
// Labels: 0 = background, 1..n in raster order of each segment's first pixel.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch {

struct LabelInputs {
  ImageShape shape;
  std::span<const std::uint8_t> mask;  // nonzero = in some segment
  std::span<const float> t;            // continuity value per pixel; empty: no depth rule
  std::span<const std::uint8_t> cls;   // PixelClass per pixel; empty: no pixel is hidden
  std::span<const std::int32_t> key;   // split key per pixel; empty: one key for all
  // A second continuity image (with t only): two pixels are also connected when this one's values
  // pass the depth rule. Connections only add, so segments only merge. Empty: none.
  std::span<const float> t_also = {};
  // Adjacent pixels of one key >= 0 are connected whatever their t (see above).
  bool join_keys = false;
};

// The depth rule above for two pixels' t values (also for callers that need the labeller's
// components without labelling the whole image, kernels/enclosed_components.h).
inline bool depth_continuous(float ta, float tb, float jump_abs, float jump_rel) {
  return std::fabs(ta - tb) <= jump_abs + jump_rel * std::min(ta, tb);
}

// Components of a whole depth image (speck removal's rule, engine/sensor_stage.cpp): a reading is
// valid when finite, positive and in [lo, hi]; 4-adjacent valid pixels are joined by
// depth_continuous, invalid ones among themselves. Bitwise, not short-circuit, so that loops over
// pixels have no branches.
inline bool valid_reading(float d, float lo, float hi) {
  return (d > 0) & (d >= lo) & (d <= hi) & (d < INFINITY);
}
inline bool readings_joined(float a, float b, float lo, float hi, float jump_abs, float jump_rel) {
  const bool va = valid_reading(a, lo, hi), vb = valid_reading(b, lo, hi);
  const bool continuous = depth_continuous(a, b, jump_abs, jump_rel);
  return (va == vb) & (!va | continuous);
}
// `starts` gets 1 for every pixel joined neither to its
// left nor to its upper neighbour (the only pixels that can be a component's first in raster
// order), 0 for the others: one branch-free pass the compiler vectorises, so that a search for
// small components (kernels/enclosed_components.h) tests the few starts, not every pixel.
// Allocation-free once `starts` has held the image.
void depth_component_starts(std::span<const float> depth, const ImageShape& shape, float lo, float hi, float jump_abs,
                            float jump_rel, std::vector<std::uint8_t>& starts);

// A horizontal run of one segment's pixels: row y, columns x0 .. x1 (inclusive).
struct PixelRun {
  int y = 0, x0 = 0, x1 = -1;
};

struct Segment {
  std::int32_t pixels = 0;
  int x_min = 0, y_min = 0, x_max = 0, y_max = 0;  // pixel bounding box, inclusive
  std::int32_t key = -1;                           // key of its pixels (-1 without a key image)
};

class Labeller {
 public:
  struct Config {
    float jump_abs = 0.05f;  // metres, >= 0
    float jump_rel = 0.0f;   // per metre of t, >= 0
  };

  Labeller();
  explicit Labeller(const Config& config);

  // labels[p] for every pixel; segments() afterwards holds segment i + 1 at index i. Returns false
  // (labels untouched, no segments) when a given image does not fit the shape. Allocation-free
  // once called for an image of this size.
  bool label(const LabelInputs& in, std::vector<std::int32_t>& labels);

  std::span<const Segment> segments() const { return segments_; }
  // The runs of segment `label` (1-based) of the last label() call, row by row, each row's runs
  // left to right: a segment's pixels without scanning its bounding box.
  std::span<const PixelRun> runs(std::int32_t label) const {
    const auto s = static_cast<std::size_t>(label);
    return std::span<const PixelRun>(runs_).subspan(static_cast<std::size_t>(run_begin_[s - 1]),
                                                     static_cast<std::size_t>(run_begin_[s] - run_begin_[s - 1]));
  }
  const Config& config() const { return config_; }

 private:
  template <class Adjacent>
  void link(const LabelInputs& in, const Adjacent& adjacent);

  Config config_;
  std::vector<std::int32_t> parent_;  // union-find forest; a root is its set's smallest index
  std::vector<Segment> segments_;
  std::vector<PixelRun> raster_runs_, runs_;  // in raster order; grouped by segment
  std::vector<std::int32_t> run_label_, run_begin_;
};

}  // namespace cellwatch
