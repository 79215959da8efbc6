#include "kernels/segment_labels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "kernels/shadow_interval.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/image_kernels_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

constexpr auto kHiddenClass = static_cast<std::uint8_t>(PixelClass::kHidden);

// Breadth-first flood fill from each unlabelled mask pixel in raster order, with the adjacency rule
// of segment_labels.h spelled out on its own.
std::vector<std::int32_t> flood_fill(const LabelInputs& in, const Labeller::Config& config) {
  const int w = in.shape.width;
  const int h = in.shape.height;
  const auto joined = [&](int a, int b) {
    if (in.mask[a] == 0 || in.mask[b] == 0) return false;
    if (!in.key.empty() && in.key[a] != in.key[b]) return false;
    if (!in.key.empty() && in.join_keys && in.key[a] >= 0) return true;
    if (!in.cls.empty() && (in.cls[a] == kHiddenClass || in.cls[b] == kHiddenClass)) return true;
    if (in.t.empty()) return true;
    const auto passes = [&](std::span<const float> t) {
      const float nearer = t[a] < t[b] ? t[a] : t[b];
      return std::fabs(t[a] - t[b]) <= config.jump_abs + config.jump_rel * nearer;
    };
    return passes(in.t) || (!in.t_also.empty() && passes(in.t_also));
  };
  std::vector<std::int32_t> labels(in.shape.pixels(), 0);
  std::int32_t next = 0;
  std::deque<int> queue;
  for (int start = 0; start < w * h; ++start) {
    if (in.mask[start] == 0 || labels[start] != 0) continue;
    labels[start] = ++next;
    queue.push_back(start);
    while (!queue.empty()) {
      const int p = queue.front();
      queue.pop_front();
      const int x = p % w;
      const int y = p / w;
      const int neighbours[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
      for (const auto& [nx, ny] : neighbours) {
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int q = ny * w + nx;
        if (labels[q] == 0 && joined(p, q)) {
          labels[q] = next;
          queue.push_back(q);
        }
      }
    }
  }
  return labels;
}

TEST(Labeller, SplitsOnDepthJumpsJoinsThroughHiddenAndSplitsByKey) {
  // Row-major 5x2. Depth steps 1 -> 2 between columns 1 and 2; column 3 is hidden.
  const ImageShape shape{5, 2};
  const std::vector<std::uint8_t> mask = {1, 1, 1, 1, 0,  //
                                          1, 1, 1, 0, 1};
  const std::vector<float> t = {1, 1.02f, 2, 9, 0,  //
                                1, 1, 2, 0, 2};
  std::vector<std::uint8_t> cls(10, 1);
  Labeller labeller(Labeller::Config{0.05f, 0.0f});
  std::vector<std::int32_t> labels;
  ASSERT_TRUE(labeller.label({shape, mask, t, {}, {}}, labels));
  EXPECT_EQ(labels, (std::vector<std::int32_t>{1, 1, 2, 3, 0, 1, 1, 2, 0, 4}));
  ASSERT_EQ(labeller.segments().size(), 4u);
  const Segment& first = labeller.segments()[0];
  EXPECT_EQ(first.pixels, 4);
  EXPECT_EQ(first.x_min, 0);
  EXPECT_EQ(first.x_max, 1);
  EXPECT_EQ(first.y_min, 0);
  EXPECT_EQ(first.y_max, 1);
  EXPECT_EQ(first.key, -1);

  cls[3] = kHiddenClass;  // the hidden pixel joins the 2 m segment next to it
  ASSERT_TRUE(labeller.label({shape, mask, t, cls, {}}, labels));
  EXPECT_EQ(labels, (std::vector<std::int32_t>{1, 1, 2, 2, 0, 1, 1, 2, 0, 3}));

  const std::vector<std::int32_t> key = {4, 4, 4, 4, 4, 7, 7, 7, 7, 7};
  ASSERT_TRUE(labeller.label({shape, mask, {}, {}, key}, labels));
  EXPECT_EQ(labels, (std::vector<std::int32_t>{1, 1, 1, 1, 0, 2, 2, 2, 0, 3}));
  EXPECT_EQ(labeller.segments()[1].key, 7);
  EXPECT_EQ(labeller.segments()[1].pixels, 3);
}

TEST(Labeller, DepthThresholdGrowsWithDistance) {
  const ImageShape shape{2, 1};
  const std::vector<std::uint8_t> mask = {1, 1};
  const std::vector<float> t = {4.0f, 4.25f};  // step 0.25 at 4 m
  std::vector<std::int32_t> labels;
  Labeller fixed(Labeller::Config{0.125f, 0.0f});
  ASSERT_TRUE(fixed.label({shape, mask, t, {}, {}}, labels));
  EXPECT_EQ(fixed.segments().size(), 2u);
  Labeller growing(Labeller::Config{0.125f, 0.03125f});  // 0.125 + 4 * 0.03125 = 0.25: joined
  ASSERT_TRUE(growing.label({shape, mask, t, {}, {}}, labels));
  EXPECT_EQ(growing.segments().size(), 1u);
  const std::vector<float> unknown = {std::numeric_limits<float>::infinity(),
                                      std::numeric_limits<float>::infinity()};
  ASSERT_TRUE(growing.label({shape, mask, unknown, {}, {}}, labels));
  EXPECT_EQ(growing.segments().size(), 2u);  // non-finite t never passes the depth test
}

TEST(Labeller, MatchesFloodFillOnRandomImages) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::int32_t> labels;
  Labeller labeller;
  long segments_seen = 0;
  const auto shapes = testing::stress_shapes(rng, testing::property_cases(200));
  for (const ImageShape& shape : shapes) {
    const std::size_t n = shape.pixels();
    const auto mask = testing::random_mask(rng, shape, u(rng) * 0.3);
    // Continuity values: the depth generator's planes and steps (invalid pixels become inf).
    auto t = testing::random_depth(rng, shape, 0.05);
    for (float& v : t) {
      if (!std::isfinite(v)) v = std::numeric_limits<float>::infinity();
    }
    std::vector<std::uint8_t> cls(n);
    for (auto& c : cls) c = static_cast<std::uint8_t>(u(rng) < 0.05 ? kHiddenClass : 1);
    std::vector<std::int32_t> key(n);
    const int keys = 1 + static_cast<int>(u(rng) * 3);
    for (int y = 0; y < shape.height; ++y)
      for (int x = 0; x < shape.width; ++x)
        key[static_cast<std::size_t>(y) * shape.width + x] = (x * keys / shape.width) - 1;
    Labeller::Config config{static_cast<float>(u(rng) * 0.2), static_cast<float>(u(rng) * 0.02)};
    labeller = Labeller(config);
    LabelInputs in{shape, mask, {}, {}, {}};
    if (u(rng) < 0.8) in.t = t;
    // A second continuity image: the first with some pixels pulled nearer (as the stage's fringe join).
    std::vector<float> t_also = t;
    for (float& v : t_also)
      if (u(rng) < 0.2) v *= static_cast<float>(0.5 + 0.5 * u(rng));
    if (!in.t.empty() && u(rng) < 0.5) in.t_also = t_also;
    if (u(rng) < 0.5) in.cls = cls;
    if (u(rng) < 0.5) in.key = key;
    in.join_keys = u(rng) < 0.3;
    ASSERT_TRUE(labeller.label(in, labels));
    const auto expected = flood_fill(in, config);
    ASSERT_EQ(labels, expected) << shape.width << "x" << shape.height;

    // Segment statistics from the oracle's labels.
    const std::int32_t count = *std::max_element(expected.begin(), expected.end());
    ASSERT_EQ(labeller.segments().size(), static_cast<std::size_t>(count));
    segments_seen += count;
    std::vector<Segment> stats(count);
    std::vector<bool> seen(count, false);
    for (int y = 0; y < shape.height; ++y) {
      for (int x = 0; x < shape.width; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * shape.width + x;
        if (expected[p] == 0) continue;
        Segment& s = stats[expected[p] - 1];
        if (!seen[expected[p] - 1]) {
          seen[expected[p] - 1] = true;
          s = {0, x, y, x, y, in.key.empty() ? -1 : in.key[p]};
        }
        ++s.pixels;
        s.x_min = std::min(s.x_min, x);
        s.x_max = std::max(s.x_max, x);
        s.y_min = std::min(s.y_min, y);
        s.y_max = std::max(s.y_max, y);
        ASSERT_EQ(s.key, in.key.empty() ? -1 : in.key[p]);
      }
    }
    for (std::int32_t i = 0; i < count; ++i) {
      const Segment& a = labeller.segments()[i];
      const Segment& b = stats[i];
      ASSERT_TRUE(a.pixels == b.pixels && a.x_min == b.x_min && a.y_min == b.y_min &&
                  a.x_max == b.x_max && a.y_max == b.y_max && a.key == b.key)
          << "segment " << i + 1;
      // Its runs: maximal, row by row and left to right, and together exactly its pixels.
      int pixels = 0;
      const PixelRun* last = nullptr;
      for (const PixelRun& r : labeller.runs(i + 1)) {
        ASSERT_LE(r.x0, r.x1);
        if (last) {
          ASSERT_TRUE(r.y > last->y || (r.y == last->y && r.x0 > last->x1 + 1)) << "segment " << i + 1;
        }
        for (int x = r.x0; x <= r.x1; ++x) ASSERT_EQ(expected[static_cast<std::size_t>(r.y) * shape.width + x], i + 1);
        const std::size_t row = static_cast<std::size_t>(r.y) * shape.width;
        if (r.x0 > 0) {
          ASSERT_NE(expected[row + r.x0 - 1], i + 1);
        }
        if (r.x1 + 1 < shape.width) {
          ASSERT_NE(expected[row + r.x1 + 1], i + 1);
        }
        pixels += r.x1 - r.x0 + 1;
        last = &r;
      }
      ASSERT_EQ(pixels, a.pixels) << "segment " << i + 1;
    }
  }
  EXPECT_GT(segments_seen, 1000);
}

TEST(Labeller, RejectsBadBuffersAndDoesNotAllocateAfterWarmUp) {
  const ImageShape shape{160, 120};
  auto rng = testing::test_rng();
  const auto mask = testing::random_mask(rng, shape, 0.2);
  const auto t = testing::random_depth(rng, shape, 0.0);
  Labeller labeller;
  std::vector<std::int32_t> labels;
  EXPECT_FALSE(labeller.label({{160, 119}, mask, {}, {}, {}}, labels));
  EXPECT_FALSE(labeller.label({shape, mask, std::span(t).first(5), {}, {}}, labels));
  EXPECT_TRUE(labels.empty());
  ASSERT_TRUE(labeller.label({shape, mask, t, {}, {}}, labels));
  // A mask whose every pixel is its own segment (worst case) still needs no allocation.
  std::vector<float> jumps(shape.pixels());
  for (std::size_t i = 0; i < jumps.size(); ++i) jumps[i] = static_cast<float>(i);
  const std::vector<std::uint8_t> full(shape.pixels(), 1);
  const auto allocations = testing::allocation_count();
  ASSERT_TRUE(labeller.label({shape, full, jumps, {}, {}}, labels));
  EXPECT_EQ(labeller.segments().size(), shape.pixels());
  ASSERT_TRUE(labeller.label({shape, mask, t, {}, {}}, labels));
  EXPECT_EQ(testing::allocation_count(), allocations);
}

}  // namespace
}  // namespace cellwatch
