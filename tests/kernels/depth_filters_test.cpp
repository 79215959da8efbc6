#include "kernels/depth_filters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/image_kernels_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::random_depth;
using testing::same_bits;

using testing::kNaN;
using testing::kInf;

class DepthFilters : public testing::SimdTargetTest {};
CELLWATCH_INSTANTIATE_FOR_SIMD_TARGETS(DepthFilters);

// Both versions on a hand-made case: expected values are written out.
std::vector<float> mean_both(const std::vector<float>& in, ImageShape shape, DepthMeanConfig config) {
  std::vector<float> simd, ref;
  EXPECT_TRUE(depth_mean_3x3(in, shape, config, simd));
  EXPECT_TRUE(reference::depth_mean_3x3(in, shape, config, ref));
  EXPECT_TRUE(same_bits(ref, simd, shape.width));
  return ref;
}
std::vector<float> flying_both(const std::vector<float>& in, ImageShape shape, FlyingPixelConfig config) {
  std::vector<float> simd, ref;
  EXPECT_TRUE(reject_flying_pixels(in, shape, config, simd));
  EXPECT_TRUE(reference::reject_flying_pixels(in, shape, config, ref));
  EXPECT_TRUE(same_bits(ref, simd, shape.width));
  return ref;
}

TEST_P(DepthFilters, MeanOfValidWindowPixels) {
  // 3x3: the centre averages all nine, a corner its four in-image pixels; the NaN and the zero
  // take no part and stay invalid.
  const std::vector<float> in = {1, 2, 3,  //
                                 4, 5, kNaN,
                                 7, 0, 9};
  const auto out = mean_both(in, {3, 3}, {});
  EXPECT_FLOAT_EQ(out[4], (1 + 2 + 3 + 4 + 5 + 7 + 9) / 7.0f);
  EXPECT_FLOAT_EQ(out[0], (1 + 2 + 4 + 5) / 4.0f);
  EXPECT_FLOAT_EQ(out[8], (5 + 9) / 2.0f);
  EXPECT_TRUE(std::isnan(out[5]));
  EXPECT_TRUE(std::isnan(out[7]));
}

TEST_P(DepthFilters, MeanFillsInvalidOnlyWhenAsked) {
  const std::vector<float> in = {2, 2, kNaN,  //
                                 2, kNaN, kNaN,
                                 kNaN, kNaN, kNaN};
  const std::vector<float> isolated = {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  DepthMeanConfig fill;
  fill.fill_invalid = true;
  EXPECT_TRUE(std::isnan(mean_both(in, {3, 3}, {})[4]));
  EXPECT_FLOAT_EQ(mean_both(in, {3, 3}, fill)[4], 2.0f);
  EXPECT_TRUE(std::isnan(mean_both(in, {3, 3}, fill)[8]));  // no valid neighbour
  for (float v : mean_both(isolated, {3, 3}, fill)) EXPECT_TRUE(std::isnan(v));
}

TEST_P(DepthFilters, MeanGateKeepsEdges) {
  // A foreground column (1 m) next to background (3 m): the plain mean drags the foreground edge
  // pixel backwards, the gated mean does not.
  const std::vector<float> in = {1, 3, 3,  //
                                 1, 3, 3,
                                 1, 3, 3};
  const auto plain = mean_both(in, {3, 3}, {});
  EXPECT_FLOAT_EQ(plain[3], (1 + 1 + 1 + 3 + 3 + 3) / 6.0f);
  DepthMeanConfig gated;
  gated.gate_abs = 0.1f;
  const auto edge = mean_both(in, {3, 3}, gated);
  EXPECT_FLOAT_EQ(edge[3], 1.0f);
  EXPECT_FLOAT_EQ(edge[4], 3.0f);
}

TEST_P(DepthFilters, FlyingPixelBetweenTwoSurfacesIsRejected) {
  // Columns: near surface 1 m | mixed pixels 2 m | far surface 3 m. Only the mixed column lies
  // between two sides; the edge pixels of both surfaces are kept.
  const ImageShape shape{5, 4};
  std::vector<float> in;
  for (int y = 0; y < shape.height; ++y)
    for (float v : {1.0f, 1.0f, 2.0f, 3.0f, 3.0f}) in.push_back(v);
  const auto out = flying_both(in, shape, {});
  for (int y = 0; y < shape.height; ++y) {
    for (int x = 0; x < shape.width; ++x) {
      const float v = out[y * shape.width + x];
      if (x == 2) {
        EXPECT_TRUE(std::isnan(v)) << x << "," << y;
      } else {
        EXPECT_EQ(v, in[y * shape.width + x]) << x << "," << y;
      }
    }
  }
}

TEST_P(DepthFilters, FlyingPixelNeighbourhoodAndThreshold) {
  // The nearer and the farther neighbour sit on the diagonals: 8-neighbourhood rejects, 4 keeps.
  const std::vector<float> in = {1, 2, 2,  //
                                 2, 2, 2,
                                 2, 2, 3};
  FlyingPixelConfig eight;
  EXPECT_TRUE(std::isnan(flying_both(in, {3, 3}, eight)[4]));
  FlyingPixelConfig four = eight;
  four.neighbourhood = Neighbourhood::k4;
  EXPECT_EQ(flying_both(in, {3, 3}, four)[4], 2.0f);
  // thr = jump_abs + jump_rel * d = 0.5 + 0.25 * 2 = 1: a step of exactly 1 is not a jump.
  FlyingPixelConfig wide = eight;
  wide.jump_abs = 0.5f;
  wide.jump_rel = 0.25f;
  EXPECT_EQ(flying_both(in, {3, 3}, wide)[4], 2.0f);
  // A tie on either side alone keeps the pixel.
  const std::vector<float> near_tie = {1, 2, 2, 2, 2, 2, 2, 2, 5};
  const std::vector<float> far_tie = {0.5f, 2, 2, 2, 2, 2, 2, 2, 3};
  EXPECT_EQ(flying_both(near_tie, {3, 3}, wide)[4], 2.0f);
  EXPECT_EQ(flying_both(far_tie, {3, 3}, wide)[4], 2.0f);
  wide.jump_abs = 0.49f;
  EXPECT_TRUE(std::isnan(flying_both(in, {3, 3}, wide)[4]));
  EXPECT_TRUE(std::isnan(flying_both(near_tie, {3, 3}, wide)[4]));
}

TEST_P(DepthFilters, FlyingPixelIgnoresInvalidNeighboursAndKeepsInvalidPixels) {
  const float neg_nan = -kNaN;
  const std::vector<float> in = {1, kNaN, -2,  //
                                 kInf, 2, 0,
                                 neg_nan, -kInf, 3};
  const auto out = flying_both(in, {3, 3}, {});
  EXPECT_TRUE(std::isnan(out[4]));  // 1 and 3 are valid neighbours on both sides
  for (int i : {1, 2, 3, 5, 6, 7}) EXPECT_TRUE(same_bits({&in[i], 1}, {&out[i], 1}, 1)) << i;
  const std::vector<float> one_side = {1, kNaN, kNaN, kInf, 2, 0, kNaN, -kInf, -3};
  EXPECT_EQ(flying_both(one_side, {3, 3}, {})[4], 2.0f);
}

DepthMeanConfig random_mean_config(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(0, 1);
  DepthMeanConfig c;
  c.fill_invalid = u(rng) < 0.5f;
  if (u(rng) < 0.6f) {
    c.gate_abs = u(rng) * 0.3f;
    c.gate_rel = u(rng) < 0.5f ? 0.0f : u(rng) * 0.05f;
  }
  return c;
}

FlyingPixelConfig random_flying_config(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(0, 1);
  FlyingPixelConfig c;
  c.jump_abs = u(rng) * 0.2f;
  c.jump_rel = u(rng) < 0.3f ? 0.0f : u(rng) * 0.05f;
  c.neighbourhood = u(rng) < 0.5f ? Neighbourhood::k4 : Neighbourhood::k8;
  return c;
}

TEST_P(DepthFilters, MatchReferenceBitForBitOnRandomImages) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<float> simd, ref;
  std::vector<std::uint32_t> list, list_ref;
  long rejected = 0;
  long mean_valid = 0;
  const auto shapes = testing::stress_shapes(rng, testing::property_cases(200));
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const ImageShape& shape = shapes[k];
    const double p_invalid = k % 10 == 3 ? 1.0 : (u(rng) < 0.2 ? 0.0 : u(rng) * 0.3);
    const auto depth = random_depth(rng, shape, p_invalid);
    const auto mean_config = random_mean_config(rng);
    ASSERT_TRUE(depth_mean_3x3(depth, shape, mean_config, simd));
    ASSERT_TRUE(reference::depth_mean_3x3(depth, shape, mean_config, ref));
    ASSERT_TRUE(same_bits(ref, simd, shape.width))
        << "mean " << shape.width << "x" << shape.height << " fill " << mean_config.fill_invalid
        << " gate " << mean_config.gate_abs << "+" << mean_config.gate_rel;
    for (float v : ref) mean_valid += is_positive_finite(v);

    const auto flying_config = random_flying_config(rng);
    ASSERT_TRUE(reject_flying_pixels(depth, shape, flying_config, simd));
    ASSERT_TRUE(reference::reject_flying_pixels(depth, shape, flying_config, ref));
    ASSERT_TRUE(same_bits(ref, simd, shape.width))
        << "flying " << shape.width << "x" << shape.height << " thr " << flying_config.jump_abs
        << "+" << flying_config.jump_rel;
    long here = 0;
    for (std::size_t i = 0; i < depth.size(); ++i) here += is_positive_finite(depth[i]) && !is_positive_finite(ref[i]);
    rejected += here;

    // The list of rejected pixels: every target as the reference, which lists exactly those
    // counted above; and on an unrelated second image (every combination of valid and invalid).
    ASSERT_TRUE(rejected_pixels(depth, ref, list));
    ASSERT_TRUE(reference::rejected_pixels(depth, ref, list_ref));
    ASSERT_EQ(list, list_ref) << shape.width << "x" << shape.height;
    ASSERT_EQ(static_cast<long>(list_ref.size()), here);
    for (std::size_t i = 1; i < list_ref.size(); ++i) ASSERT_LT(list_ref[i - 1], list_ref[i]);
    const auto other = random_depth(rng, shape, u(rng));
    ASSERT_TRUE(rejected_pixels(depth, other, list));
    ASSERT_TRUE(reference::rejected_pixels(depth, other, list_ref));
    ASSERT_EQ(list, list_ref) << shape.width << "x" << shape.height;
  }
  // The random images exercise both kernels' interesting branches.
  EXPECT_GT(rejected, 100);
  EXPECT_GT(mean_valid, 10000);
}

TEST_P(DepthFilters, RejectBadBuffersAndDoNotAllocateAfterWarmUp) {
  const ImageShape shape{64, 48};
  auto rng = testing::test_rng();
  const auto depth = random_depth(rng, shape, 0.1);
  std::vector<float> out;
  EXPECT_FALSE(depth_mean_3x3(std::span(depth).first(depth.size() - 1), shape, {}, out));
  EXPECT_FALSE(reject_flying_pixels(depth, {64, 47}, {}, out));
  EXPECT_FALSE(reject_flying_pixels(depth, {-64, -48}, {}, out));
  std::vector<float> in_place = depth;
  EXPECT_FALSE(depth_mean_3x3(in_place, shape, {}, in_place));
  EXPECT_FALSE(reference::depth_mean_3x3(in_place, shape, {}, in_place));
  {
    const auto first_call = testing::allocation_count();  // the counter sees the first call's
    ASSERT_TRUE(depth_mean_3x3(depth, shape, {}, out));   // allocation
    EXPECT_GT(testing::allocation_count(), first_call);
  }
  std::vector<std::uint32_t> list;
  list.reserve(shape.pixels());
  EXPECT_FALSE(rejected_pixels(depth, std::span(depth).first(depth.size() - 1), list));
  const auto allocations = testing::allocation_count();
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(depth_mean_3x3(depth, shape, {}, out));
    ASSERT_TRUE(reject_flying_pixels(depth, shape, {}, out));
    ASSERT_TRUE(rejected_pixels(depth, out, list));
  }
  EXPECT_EQ(testing::allocation_count(), allocations);
}

}  // namespace
}  // namespace cellwatch
