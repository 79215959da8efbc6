#include "kernels/footprint_dilation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/image_kernels_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::same_values;
using testing::kInf;

class FootprintDilation : public testing::SimdTargetTest {};
CELLWATCH_INSTANTIATE_FOR_SIMD_TARGETS(FootprintDilation);

// Near depths as the stage makes them: empty (+inf), hidden (0), surfaces on a few quantised
// levels (ties between window pixels are common), in blobs.
std::vector<float> random_near(std::mt19937_64& rng, const ImageShape& shape) {
  std::uniform_real_distribution<double> u(0, 1);
  const double empty = u(rng), hidden = 0.1 * u(rng);
  const int levels = 1 + static_cast<int>(u(rng) * 6);
  const auto mask = testing::random_mask(rng, shape, 0.3 + 0.5 * u(rng));
  std::vector<float> near(shape.pixels());
  for (std::size_t p = 0; p < near.size(); ++p) {
    const double r = u(rng);
    near[p] = mask[p] == 0 && r < empty ? kInf
              : r < hidden              ? 0.0f
                                        : 0.5f + static_cast<float>(static_cast<int>(u(rng) * levels)) * 0.25f;
  }
  return near;
}

TEST_P(FootprintDilation, MatchesTheReferenceAndTheWindowMinimum) {
  auto rng = testing::test_rng();
  std::uniform_int_distribution<std::int32_t> key(-1, 5);
  std::vector<float> out, ref, out_k, ref_k;
  std::vector<std::int32_t> keys_out, keys_ref;
  const auto shapes = testing::stress_shapes(rng, testing::property_cases(200));
  for (const ImageShape& shape : shapes) {
    const std::vector<float> near = random_near(rng, shape);
    std::vector<std::int32_t> keys(near.size());
    for (auto& k : keys) k = key(rng);
    ASSERT_TRUE(dilate_footprints(near, shape, out));
    ASSERT_TRUE(reference::dilate_footprints(near, shape, ref));
    ASSERT_TRUE(same_values<float>(ref, out, shape.width)) << shape.width << "x" << shape.height;
    ASSERT_TRUE(dilate_footprints(near, keys, shape, out_k, keys_out));
    ASSERT_TRUE(reference::dilate_footprints(near, keys, shape, ref_k, keys_ref));
    ASSERT_TRUE(same_values<float>(ref, out_k, shape.width));
    ASSERT_TRUE(same_values<std::int32_t>(keys_ref, keys_out, shape.width)) << shape.width << "x" << shape.height;
    // The oracle: the minimum over the in-image 3x3 window, and a key of a pixel holding it.
    const int w = shape.width, h = shape.height;
    for (int v = 0; v < h; ++v)
      for (int x = 0; x < w; ++x) {
        float m = kInf;
        bool key_found = false;
        const std::size_t c = static_cast<std::size_t>(v) * w + x;
        for (int y = std::max(0, v - 1); y <= std::min(h - 1, v + 1); ++y)
          for (int z = std::max(0, x - 1); z <= std::min(w - 1, x + 1); ++z) m = std::min(m, near[static_cast<std::size_t>(y) * w + z]);
        for (int y = std::max(0, v - 1); y <= std::min(h - 1, v + 1); ++y)
          for (int z = std::max(0, x - 1); z <= std::min(w - 1, x + 1); ++z) {
            const std::size_t q = static_cast<std::size_t>(y) * w + z;
            key_found = key_found || (near[q] == m && keys[q] == keys_out[c]);
          }
        ASSERT_EQ(out[c], m) << "pixel " << x << ", " << v;
        ASSERT_TRUE(key_found) << "pixel " << x << ", " << v;
        if (near[c] == m) {
          ASSERT_EQ(keys_out[c], keys[c]) << "the centre wins ties";
        }
      }
  }
}

TEST_P(FootprintDilation, RejectsBadBuffersAndDoesNotAllocateAfterWarmUp) {
  const ImageShape shape{97, 31};
  auto rng = testing::test_rng();
  const std::vector<float> near = random_near(rng, shape);
  const std::vector<std::int32_t> keys(near.size(), 3);
  std::vector<float> out, same = near;
  std::vector<std::int32_t> keys_out, keys_same = keys;
  EXPECT_FALSE(dilate_footprints(near, {97, 30}, out));
  EXPECT_FALSE(dilate_footprints(same, shape, same));
  EXPECT_FALSE(dilate_footprints(near, keys_same, shape, out, keys_same));
  EXPECT_FALSE(dilate_footprints(near, std::span<const std::int32_t>(keys).first(10), shape, out, keys_out));
  EXPECT_FALSE(reference::dilate_footprints(same, shape, same));
  ASSERT_TRUE(dilate_footprints(near, shape, out));
  ASSERT_TRUE(dilate_footprints(near, keys, shape, out, keys_out));
  const auto allocations = testing::allocation_count();
  ASSERT_TRUE(dilate_footprints(near, shape, out));
  ASSERT_TRUE(dilate_footprints(near, keys, shape, out, keys_out));
  EXPECT_EQ(testing::allocation_count(), allocations);
}

}  // namespace
}  // namespace cellwatch
