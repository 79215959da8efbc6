// Min-pooling: every SIMD target against the scalar reference (the same floats), the reference
// against the definition (a block reads its nearest reading, or 0 when any reading is invalid),
// shapes that are not multiples of k refused, and no allocation once warmed up.
#include "kernels/depth_pool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>

#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/image_kernels_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::kInf;
using testing::kNaN;

class DepthPool : public testing::SimdTargetTest {};
CELLWATCH_INSTANTIATE_FOR_SIMD_TARGETS(DepthPool);

TEST_P(DepthPool, ABlockReadsItsNearestReadingOrInvalid) {
  // 4 x 2 image, k = 2: blocks {1, 2, 5, 6} -> 1; {3, NaN, 7, 8} -> invalid; k = 1 is the
  // image with invalid readings as 0.
  const std::vector<float> in = {1.5f, 2, 3, kNaN,  //
                                 5, 0.9f, 7, 8};
  DepthPooler pooler({.block = 2, .min_range = 0.5f, .max_range = 7.5f});
  std::vector<float> out, ref;
  ASSERT_TRUE(pooler.pool(in, {4, 2}, out));
  ASSERT_TRUE(reference::pool_depth(in, {4, 2}, pooler.config(), ref));
  EXPECT_EQ(out, (std::vector<float>{0.9f, 0.0f}));
  EXPECT_EQ(ref, out);
  // A reading beyond max_range, or below min_range, is invalid as in shadow_intervals.
  DepthPooler narrow({.block = 2, .min_range = 1.0f, .max_range = 6.0f});
  ASSERT_TRUE(narrow.pool(in, {4, 2}, out));
  EXPECT_EQ(out, (std::vector<float>{0.0f, 0.0f}));
  DepthPooler one({.block = 1, .min_range = 0.5f, .max_range = 7.5f});
  ASSERT_TRUE(one.pool(in, {4, 2}, out));
  EXPECT_EQ(out, (std::vector<float>{1.5f, 2, 3, 0, 5, 0.9f, 7, 0}));
}

TEST_P(DepthPool, RefusesShapesThatAreNotMultiplesOfTheBlock) {
  const std::vector<float> in(12, 1.0f);
  std::vector<float> out{7.0f};
  DepthPooler pooler({.block = 3, .min_range = 0.5f, .max_range = 7.5f});
  EXPECT_FALSE(pooler.pool(in, {4, 3}, out));   // width 4
  EXPECT_FALSE(pooler.pool(in, {6, 3}, out));   // 18 pixels expected, 12 given
  EXPECT_EQ(out, std::vector<float>{7.0f});     // untouched
  EXPECT_FALSE(DepthPooler({.block = 0, .min_range = 0.5f, .max_range = 7.5f}).pool(in, {4, 3}, out));
  EXPECT_FALSE(reference::pool_depth(in, {4, 3}, pooler.config(), out));
  EXPECT_TRUE(pooler.pool(in, {3, 4}, out) == false);  // height 4
  EXPECT_TRUE(DepthPooler({.block = 3, .min_range = 0.5f, .max_range = 7.5f}).pool(std::vector<float>(18, 1.0f), {6, 3}, out));
  EXPECT_EQ(out, (std::vector<float>{1.0f, 1.0f}));
}

TEST_P(DepthPool, EveryTargetGivesTheReferencesBlocksAndTheReferenceTheDefinition) {
  std::mt19937_64 rng(11);
  int invalid_blocks = 0, valid_blocks = 0, dropped = 0;
  for (int c = 0; c < testing::property_cases(400); ++c) {
    const int k = 1 + c % 5;
    std::uniform_int_distribution<int> side(1, 48);
    const ImageShape shape{k * side(rng), k * (1 + side(rng) / 2)};
    const auto depth = testing::random_depth(rng, shape, c % 4 == 0 ? 0.0 : 0.01 * (c % 7));
    const DepthPoolConfig config{.block = k, .min_range = 0.3f + 0.1f * (c % 3), .max_range = 5.5f + (c % 2),
                                 .drop_isolated_invalid = c % 2 == 1};
    DepthPooler pooler(config);
    std::vector<float> out, ref;
    ASSERT_TRUE(pooler.pool(depth, shape, out));
    ASSERT_TRUE(reference::pool_depth(depth, shape, config, ref));
    ASSERT_TRUE(testing::same_bits(ref, out, shape.width / k)) << "case " << c << " k " << k;
    const ImageShape ps = pooled_shape(shape, k);
    for (int v = 0; v < ps.height; ++v)
      for (int u = 0; u < ps.width; ++u) {
        bool invalid = false;
        float nearest = kInf;
        const auto ok = [&](int x, int y) {
          const float d = depth[static_cast<size_t>(y * shape.width + x)];
          return d > 0 && d < kInf && d >= config.min_range && d <= config.max_range;
        };
        for (int y = v * k; y < (v + 1) * k; ++y)
          for (int x = u * k; x < (u + 1) * k; ++x) {
            const float d = depth[static_cast<size_t>(y * shape.width + x)];
            if (ok(x, y)) {
              nearest = std::min(nearest, d);
              continue;
            }
            const bool isolated = config.drop_isolated_invalid && k > 1 && x > 0 && y > 0 && x + 1 < shape.width &&
                                  y + 1 < shape.height && ok(x - 1, y) && ok(x + 1, y) && ok(x, y - 1) && ok(x, y + 1);
            if (isolated) {
              ++dropped;
            } else {
              invalid = true;
            }
          }
        const float got = ref[static_cast<size_t>(v * ps.width + u)];
        ASSERT_EQ(got, invalid ? 0.0f : nearest) << "case " << c << " block (" << u << ", " << v << ")";
        (invalid ? invalid_blocks : valid_blocks) += 1;
      }
  }
  EXPECT_GT(invalid_blocks, 100);
  EXPECT_GT(valid_blocks, 1000);
  EXPECT_GT(dropped, 100);  // isolated invalid readings left out
}

TEST_P(DepthPool, AnIsolatedInvalidReadingIsLeftOutOfItsBlock) {
  // 6 x 4, k = 2. The NaN at (2, 1) has four valid neighbours: its block reads 1.0 with the drop,
  // 0 without. The NaN at (0, 2) lies on the border and the 0 at (4, 2) next to another invalid
  // reading: both keep their blocks invalid either way.
  const std::vector<float> in = {1, 1, 1, 1, 1, 1,  //
                                 1, 1, kNaN, 1, 1, 1,
                                 kNaN, 2, 2, 2, 0, 0,
                                 2, 2, 2, 2, 2, 2};
  DepthPooler drop({.block = 2, .min_range = 0.5f, .max_range = 7.5f, .drop_isolated_invalid = true});
  DepthPooler keep({.block = 2, .min_range = 0.5f, .max_range = 7.5f});
  std::vector<float> out, ref;
  ASSERT_TRUE(drop.pool(in, {6, 4}, out));
  EXPECT_EQ(out, (std::vector<float>{1, 1, 1, 0, 2, 0}));
  ASSERT_TRUE(reference::pool_depth(in, {6, 4}, drop.config(), ref));
  EXPECT_EQ(ref, out);
  ASSERT_TRUE(keep.pool(in, {6, 4}, out));
  EXPECT_EQ(out, (std::vector<float>{1, 0, 1, 0, 2, 0}));
}

TEST(DepthPoolBodies, ABlockReadsItsNearestBodyPixelAndItsId) {
  // Against the definition on random virtual images: bodies where the depth is finite, none
  // (NaN, id -1) elsewhere, and a few body ids on odd readings (+inf, NaN: never nearest; -0
  // beside +0: the first one's bits); a block's id is its nearest body pixel's, the first in
  // raster order at a tie.
  std::mt19937_64 rng(3);
  int none = 0, some = 0;
  for (int c = 0; c < testing::property_cases(300); ++c) {
    const int k = 1 + c % 4;
    std::uniform_int_distribution<int> side(1, 30);
    const ImageShape shape{k * side(rng), k * side(rng)};
    std::vector<float> depth(shape.pixels());
    std::vector<std::int32_t> ids(shape.pixels());
    std::uniform_int_distribution<int> kind(0, 9), id(0, 5), odd(0, 49);
    std::uniform_real_distribution<float> d(0.5f, 1.5f);
    const float odd_values[] = {kInf, kNaN, 0.0f, -0.0f};
    for (size_t p = 0; p < depth.size(); ++p) {
      const bool body = kind(rng) < 4;
      ids[p] = body ? id(rng) : -1;
      depth[p] = body ? std::round(d(rng) * 8) / 8 : kNaN;  // rounded: ties happen
      if (body && c % 3 == 1 && odd(rng) < 4) depth[p] = odd_values[odd(rng) % 4];
    }
    std::vector<float> out;
    std::vector<std::int32_t> out_ids;
    ASSERT_TRUE(pool_nearest_body(depth, ids, shape, k, out, out_ids));
    const ImageShape ps = pooled_shape(shape, k);
    ASSERT_EQ(out.size(), ps.pixels());
    for (int v = 0; v < ps.height; ++v)
      for (int u = 0; u < ps.width; ++u) {
        float nearest = kInf;
        std::int32_t first = -1;
        for (int y = v * k; y < (v + 1) * k; ++y)
          for (int x = u * k; x < (u + 1) * k; ++x) {
            const size_t p = static_cast<size_t>(y * shape.width + x);
            if (ids[p] >= 0 && depth[p] < nearest) nearest = depth[p], first = ids[p];
          }
        const size_t q = static_cast<size_t>(v * ps.width + u);
        ASSERT_EQ(out_ids[q], first) << "case " << c;
        if (first < 0) {
          ASSERT_TRUE(std::isnan(out[q]));
          ++none;
        } else {
          ASSERT_EQ(std::bit_cast<std::uint32_t>(out[q]), std::bit_cast<std::uint32_t>(nearest)) << "case " << c;
          ++some;
        }
      }
  }
  EXPECT_GT(none, 100);
  EXPECT_GT(some, 1000);
  std::vector<float> out{1.0f};
  std::vector<std::int32_t> out_ids;
  EXPECT_FALSE(pool_nearest_body(std::vector<float>(6, 1.0f), std::vector<std::int32_t>(6, 0), {3, 2}, 2, out, out_ids));
  EXPECT_EQ(out, std::vector<float>{1.0f});
}

TEST_P(DepthPool, NoAllocationOnceWarmedUp) {
  std::mt19937_64 rng(5);
  const ImageShape shape{640, 480};
  const auto depth = testing::random_depth(rng, shape, 0.01);
  DepthPooler pooler({.block = 4, .min_range = 0.2f, .max_range = 7.5f});
  std::vector<float> out;
  const auto first_call = testing::allocation_count();  // the counter sees the first call's
  ASSERT_TRUE(pooler.pool(depth, shape, out));           // allocations
  EXPECT_GT(testing::allocation_count(), first_call);
  const auto allocations = testing::allocation_count();
  ASSERT_TRUE(pooler.pool(depth, shape, out));
  EXPECT_EQ(testing::allocation_count(), allocations);
  EXPECT_EQ(out.size(), 160u * 120u);
}

}  // namespace
}  // namespace cellwatch
