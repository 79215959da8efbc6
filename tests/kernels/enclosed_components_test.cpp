#include "kernels/enclosed_components.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "kernels/segment_labels.h"
#include "kernels/shadow_interval.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/image_kernels_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

// Oracle: the whole image labelled (Labeller), every component judged against every outside
// 4-neighbour of every pixel.
std::vector<std::vector<std::size_t>> enclosed_by_labelling(const LabelInputs& in, int limit, const auto& bounds) {
  Labeller labeller(Labeller::Config{0.1f, 0.02f});
  std::vector<std::int32_t> labels;
  EXPECT_TRUE(labeller.label(in, labels));
  const std::size_t w = static_cast<std::size_t>(in.shape.width), h = static_cast<std::size_t>(in.shape.height);
  std::vector<std::vector<std::size_t>> members(labeller.segments().size());
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (labels[p] > 0) members[static_cast<std::size_t>(labels[p]) - 1].push_back(p);
  std::vector<std::vector<std::size_t>> out;
  for (auto& c : members) {
    if (c.size() >= static_cast<std::size_t>(limit)) continue;
    bool closed = true;
    for (const std::size_t p : c) {
      const std::size_t x = p % w, y = p / w;
      if (x == 0 || y == 0 || x + 1 == w || y + 1 == h) {
        closed = false;
        break;
      }
      for (const std::size_t q : {p - 1, p + 1, p - w, p + w})
        if (labels[q] != labels[p] && !bounds(p, q)) closed = false;
    }
    if (closed) out.push_back(c);
  }
  return out;
}

// small_enclosed_components against the oracle on one image (with `starts`, if given, too);
// returns how many it found.
long expect_same_as_labelling(const LabelInputs& labelled, int limit, const auto& in, const auto& connected,
                              const auto& bounds, std::span<const std::uint8_t> starts = {}) {
  const auto expected = enclosed_by_labelling(labelled, limit, bounds);
  std::vector<std::vector<std::size_t>> got;
  std::vector<std::size_t> found;
  small_enclosed_components(labelled.shape, limit, in, connected, bounds, found, [&](std::span<const std::size_t> c) {
    EXPECT_EQ(*std::min_element(c.begin(), c.end()), c.front());  // found from its first pixel
    got.emplace_back(c.begin(), c.end());
  });
  if (!starts.empty()) {  // skipping the pixels that start nothing finds the same, in the same order
    std::vector<std::vector<std::size_t>> with_starts;
    small_enclosed_components(
        labelled.shape, limit, in, connected, bounds, found,
        [&](std::span<const std::size_t> c) { with_starts.emplace_back(c.begin(), c.end()); }, starts);
    EXPECT_EQ(with_starts, got);
  }
  const ImageShape& shape = labelled.shape;
  EXPECT_EQ(got.size(), expected.size()) << shape.width << "x" << shape.height << " limit " << limit;
  for (std::size_t i = 0; i < std::min(got.size(), expected.size()); ++i) {
    std::sort(got[i].begin(), got[i].end());
    EXPECT_EQ(got[i], expected[i]) << shape.width << "x" << shape.height;  // both in raster order
  }
  return static_cast<long>(got.size());
}

// Valid pixels joined by the labeller's depth rule, invalid ones among themselves (the rule of
// speck removal, engine/sensor_stage.cpp); bounded by farther valid neighbours.
TEST(EnclosedComponents, SmallComponentsMatchTheLabellingOnRandomImages) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  long seen = 0;
  for (const ImageShape& shape : testing::stress_shapes(rng, testing::property_cases(100))) {
    const std::size_t n = shape.pixels();
    // Noisy depth with many small islands: the generator's planes and steps plus speckle.
    auto depth = testing::random_depth(rng, shape, 0.1);
    for (float& d : depth)
      if (u(rng) < 0.15) d = static_cast<float>(0.5 + 4 * u(rng));
    const auto valid = [&](std::size_t p) { return std::isfinite(depth[p]) && depth[p] > 0; };
    std::vector<std::uint8_t> mask(n, 1), cls(n);
    std::vector<std::int32_t> key(n);
    std::vector<float> t(n);
    for (std::size_t p = 0; p < n; ++p) {
      cls[p] = valid(p) ? 1 : static_cast<std::uint8_t>(PixelClass::kHidden);
      key[p] = valid(p) ? 0 : 1;
      t[p] = valid(p) ? depth[p] : 0.0f;
    }
    const auto connected = [&](std::size_t p, std::size_t q) {
      return valid(p) == valid(q) && (!valid(p) || depth_continuous(depth[p], depth[q], 0.1f, 0.02f));
    };
    // The starts kernel against the rule, pixel by pixel: joined neither left nor up.
    std::vector<std::uint8_t> starts;
    depth_component_starts(depth, shape, 0.0f, INFINITY, 0.1f, 0.02f, starts);
    ASSERT_EQ(starts.size(), n);
    const std::size_t w = static_cast<std::size_t>(shape.width);
    for (std::size_t p = 0; p < n; ++p) {
      const bool left = p % w > 0 && connected(p, p - 1), up = p >= w && connected(p, p - w);
      ASSERT_EQ(starts[p], !left && !up) << "pixel " << p << " of " << shape.width << "x" << shape.height;
    }
    const auto bounds = [&](std::size_t p, std::size_t q) { return valid(q) && (!valid(p) || depth[q] > depth[p]); };
    const int limit = 1 + static_cast<int>(u(rng) * 6);
    seen += expect_same_as_labelling({shape, mask, t, cls, key}, limit, [](std::size_t) { return true; }, connected,
                                     bounds, starts);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(seen, 100);  // the images do have enclosed specks
}

// A mask with the labeller's mask-only rule (the known holes of the sensor stage), and a
// bounds rule that rejects some neighbours.
TEST(EnclosedComponents, MaskComponentsMatchTheLabellingOnRandomMasks) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  long seen = 0;
  for (const ImageShape& shape : testing::stress_shapes(rng, testing::property_cases(100))) {
    const auto mask = testing::random_mask(rng, shape, 0.1 + 0.4 * u(rng));
    std::vector<std::uint8_t> open(shape.pixels());
    for (auto& o : open) o = u(rng) < 0.03;
    const auto in = [&](std::size_t p) { return mask[p] != 0; };
    const auto bounds = [&](std::size_t, std::size_t q) { return open[q] == 0; };
    const int limit = 2 + static_cast<int>(u(rng) * 5);
    seen += expect_same_as_labelling({shape, mask, {}, {}, {}}, limit, in, [](std::size_t, std::size_t) { return true; },
                                     bounds);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(seen, 100);
}

TEST(EnclosedComponents, NoAllocationOnceTheScratchHoldsTheLimit) {
  const ImageShape shape{64, 48};
  std::vector<float> depth(shape.pixels(), 3.0f);
  for (std::size_t p = 200; p < depth.size(); p += 37) depth[p] = 1.0f;  // isolated near specks
  std::vector<std::size_t> found;
  found.reserve(4);
  int specks = 0;
  const auto run = [&] {
    small_enclosed_components(
        shape, 4, [](std::size_t) { return true; },
        [&](std::size_t p, std::size_t q) { return depth_continuous(depth[p], depth[q], 0.1f, 0.02f); },
        [&](std::size_t p, std::size_t q) { return depth[q] > depth[p]; }, found,
        [&](std::span<const std::size_t>) { ++specks; });
  };
  const auto before = testing::allocation_count();
  run();
  EXPECT_EQ(testing::allocation_count(), before);
  EXPECT_GT(specks, 40);
}

}  // namespace
}  // namespace cellwatch
