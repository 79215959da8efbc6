#include "kernels/flying_pixel_resolution.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "kernels/depth_filters.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/image_kernels_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::kInf;

std::vector<float> filtered(const std::vector<float>& depth, ImageShape shape, FlyingPixelConfig config = {}) {
  std::vector<float> out;
  std::vector<std::uint32_t> kept;
  EXPECT_TRUE(reject_flying_pixels(depth, shape, config, out));
  const std::vector<float> marked = out;
  EXPECT_TRUE(resolve_flying_pixels(depth, shape, out, kept));
  // kept: exactly the rejected pixels that ended at their reading, in raster order.
  std::vector<std::uint32_t> expect;
  for (size_t p = 0; p < depth.size(); ++p)
    if (is_positive_finite(depth[p]) && std::isnan(marked[p]) && out[p] == depth[p])
      expect.push_back(static_cast<std::uint32_t>(p));
  EXPECT_EQ(kept, expect);
  return out;
}

// The smallest valid depth of the 3x3 window around (x, y), brute force.
float window_min(const std::vector<float>& d, ImageShape shape, int x, int y) {
  float m = kInf;
  for (int yy = std::max(0, y - 1); yy <= std::min(shape.height - 1, y + 1); ++yy)
    for (int xx = std::max(0, x - 1); xx <= std::min(shape.width - 1, x + 1); ++xx) {
      const float v = d[static_cast<size_t>(yy) * shape.width + xx];
      if (is_positive_finite(v)) m = std::min(m, v);
    }
  return m;
}
float window_max(const std::vector<float>& d, ImageShape shape, int x, int y) {
  float m = 0;
  for (int yy = std::max(0, y - 1); yy <= std::min(shape.height - 1, y + 1); ++yy)
    for (int xx = std::max(0, x - 1); xx <= std::min(shape.width - 1, x + 1); ++xx) {
      const float v = d[static_cast<size_t>(yy) * shape.width + xx];
      if (is_positive_finite(v)) m = std::max(m, v);
    }
  return m;
}

// random_depth's scenes plus steep ramps (surfaces at grazing angles, whose pixels all lie between
// their neighbours) and spheres (whose silhouettes do).
std::vector<float> scene_with_steep_surfaces(std::mt19937_64& rng, ImageShape shape) {
  std::vector<float> d = testing::random_depth(rng, shape, 0.02);
  std::uniform_real_distribution<double> u(0, 1);
  const int shapes = static_cast<int>(u(rng) * 5);
  for (int i = 0; i < shapes; ++i) {
    const double cx = u(rng) * shape.width, cy = u(rng) * shape.height, r = 2 + u(rng) * 10;
    const double base = 0.5 + 4 * u(rng), gx = (u(rng) - 0.5) * 0.6, gy = (u(rng) - 0.5) * 0.6;
    const bool sphere = u(rng) < 0.5;
    for (int y = 0; y < shape.height; ++y)
      for (int x = 0; x < shape.width; ++x) {
        const double dx = x - cx, dy = y - cy, rr = dx * dx + dy * dy;
        if (rr > r * r) continue;
        // A sphere of radius r pixels at 0.02 m per pixel of depth; a ramp of gradient (gx, gy).
        const double z = sphere ? base - 0.02 * std::sqrt(r * r - rr) * 10 / r : base + gx * dx + gy * dy;
        float& p = d[static_cast<size_t>(y) * shape.width + x];
        if (z > 0.05 && (!is_positive_finite(p) || z < p)) p = static_cast<float>(z);
      }
  }
  return d;
}

TEST(FlyingPixelResolution, NeverMakesAFootprintStartFartherThanTheRawImage) {
  const ImageShape shape{37, 29};
  long rejected = 0, moved = 0;
  const int cases = testing::property_cases(600);
  for (int k = 0; k < cases; ++k) {
    auto rng = testing::case_rng(k);
    const std::vector<float> raw = scene_with_steep_surfaces(rng, shape);
    FlyingPixelConfig config;
    config.jump_abs = static_cast<float>(0.02 + 0.1 * std::uniform_real_distribution<double>(0, 1)(rng));
    config.neighbourhood = k % 3 == 0 ? Neighbourhood::k4 : Neighbourhood::k8;
    std::vector<float> marked;
    ASSERT_TRUE(reject_flying_pixels(raw, shape, config, marked));
    const std::vector<float> out = filtered(raw, shape, config);
    for (int y = 0; y < shape.height; ++y)
      for (int x = 0; x < shape.width; ++x) {
        const size_t p = static_cast<size_t>(y) * shape.width + x;
        ASSERT_LE(window_min(out, shape, x, y), window_min(raw, shape, x, y)) << testing::case_label(k) << " at " << x << "," << y;
        const bool was_rejected = is_positive_finite(raw[p]) && !is_positive_finite(marked[p]);
        if (!was_rejected) {
          ASSERT_TRUE(out[p] == raw[p] || (std::isnan(out[p]) && std::isnan(raw[p]))) << testing::case_label(k) << " at " << x << "," << y;
          continue;
        }
        ++rejected;
        // Valid, and either its reading or its window's farthest.
        ASSERT_TRUE(out[p] == raw[p] || out[p] == window_max(raw, shape, x, y)) << testing::case_label(k) << " at " << x << "," << y;
        moved += out[p] != raw[p];
      }
  }
  // The filter still does something, although these scenes are mostly steep surfaces (about a
  // sixth of their rejected pixels move).
  EXPECT_GT(rejected, 10 * cases);
  EXPECT_GT(moved, rejected / 10);
  std::printf("%ld rejected pixels, %ld moved to their background\n", rejected, moved);
}

TEST(FlyingPixelResolution, AMixedPixelTheForegroundStillCoversMovesToTheBackground) {
  // A jagged edge: the foreground (1 m) reaches past the mixed pixel (2 m) in the rows above and
  // below, so every footprint around it keeps a nearer start without it.
  const ImageShape shape{5, 3};
  const std::vector<float> in = {1, 1, 1, 3, 3,  //
                                 1, 1, 2, 3, 3,  //
                                 1, 1, 1, 3, 3};
  EXPECT_EQ(filtered(in, shape)[7], 3.0f);
}

TEST(FlyingPixelResolution, AStraightEdgesMixedColumnStaysWhereTheBackgroundsFootprintsNeedIt) {
  // Near surface | in-between column | far surface: the far column's footprints have nothing nearer
  // than the in-between column, which may be a real surface reaching into them.
  const ImageShape shape{5, 4};
  std::vector<float> in;
  for (int y = 0; y < shape.height; ++y)
    for (float v : {1.0f, 1.0f, 2.0f, 3.0f, 3.0f}) in.push_back(v);
  const std::vector<float> out = filtered(in, shape);
  EXPECT_EQ(out[2], 2.0f);  // the first row's: nothing decided above it covers the far footprints
  for (int y = 0; y < shape.height; ++y) EXPECT_LE(window_min(out, shape, 3, y), 2.0f) << y;
}

TEST(FlyingPixelResolution, TheLastPixelsOfASteepSurfaceBeforeTheFloorStay) {
  // The paper cell, cam0 at t = 23.13 s (the bug this was written for): the worker's lower leg seen
  // at a grazing angle (about 8 cm of depth per pixel) above the floor, which lies outside the clip
  // box. The old rule (every rejected pixel takes its farthest neighbour) gave the floor's depth to
  // every leg pixel next to it, and the leg's surface reaching into the floor pixel below (4,4)
  // was in no footprint.
  const ImageShape shape{7, 7};
  const std::vector<float> in = {4.180f, 4.095f, 4.014f, 3.936f, 3.862f, 3.711f, 3.678f,  //
                                 4.467f, 4.113f, 4.029f, 3.950f, 3.873f, 3.725f, 3.696f,  //
                                 4.444f, 4.171f, 4.081f, 3.996f, 3.915f, 3.741f, 3.715f,  //
                                 4.421f, 4.424f, 4.427f, 4.430f, 4.063f, 3.949f, 3.734f,  //
                                 4.399f, 4.402f, 4.405f, 4.408f, 4.411f, 4.414f, 4.417f,  //
                                 4.377f, 4.380f, 4.383f, 4.386f, 4.389f, 4.392f, 4.395f,  //
                                 4.355f, 4.358f, 4.361f, 4.364f, 4.367f, 4.370f, 4.373f};
  FlyingPixelConfig config;
  config.jump_abs = 0.05f;
  config.jump_rel = 0.01f;
  const std::vector<float> out = filtered(in, shape, config);
  EXPECT_EQ(out[2 * 7 + 3], 3.996f);                  // the leg pixel above the floor pixel (3, 3)
  EXPECT_LE(window_min(out, shape, 3, 3), 3.996f);  // whose footprint it reaches into
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_LE(window_min(out, shape, x, y), window_min(in, shape, x, y)) << x << "," << y;
}

TEST(FlyingPixelResolution, RejectsBuffersThatDoNotFitAndAllocatesNothingWhenWarm) {
  const ImageShape shape{16, 12};
  auto rng = testing::case_rng(1);
  const std::vector<float> raw = scene_with_steep_surfaces(rng, shape);
  std::vector<float> out;
  std::vector<std::uint32_t> kept;
  ASSERT_TRUE(reject_flying_pixels(raw, shape, {}, out));
  std::vector<float> short_out(out.begin(), out.end() - 1);
  EXPECT_FALSE(resolve_flying_pixels(raw, shape, short_out, kept));
  EXPECT_FALSE(resolve_flying_pixels(std::span<const float>(raw).first(raw.size() - 1), shape, out, kept));
  ASSERT_TRUE(resolve_flying_pixels(raw, shape, out, kept));
  ASSERT_TRUE(reject_flying_pixels(raw, shape, {}, out));
  const std::uint64_t before = testing::allocation_count();
  EXPECT_TRUE(resolve_flying_pixels(raw, shape, out, kept));
  EXPECT_EQ(testing::allocation_count(), before);
}

}  // namespace
}  // namespace cellwatch
