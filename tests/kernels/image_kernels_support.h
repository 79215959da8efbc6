// Shared pieces of the image-kernel tests: running a suite once per compiled SIMD target, image
// shapes that stress the vector loops, random depth images with every kind of invalid pixel,
// bitwise comparison.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch::testing {

// The float specials the image-kernel suites write into their images.
inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Parameterised by a Highway target: SetUp forces the kernels onto it (and checks that dispatch
// really goes there), TearDown restores the automatic choice.
class SimdTargetTest : public ::testing::TestWithParam<std::int64_t> {
 protected:
  void SetUp() override;
  void TearDown() override;
};
std::string simd_target_param_name(const ::testing::TestParamInfo<std::int64_t>& info);
std::vector<std::int64_t> simd_targets_under_test();

#define CELLWATCH_INSTANTIATE_FOR_SIMD_TARGETS(suite)                                  \
  INSTANTIATE_TEST_SUITE_P(Simd, suite,                                                \
                           ::testing::ValuesIn(::cellwatch::testing::simd_targets_under_test()), \
                           ::cellwatch::testing::simd_target_param_name)

// Degenerate and lane-unfriendly sizes (1xN, Nx1, widths around 16/32/64 lanes), then `random`
// more with width 1..200 and height 1..150.
std::vector<ImageShape> stress_shapes(std::mt19937_64& rng, int random);

// A depth image of planar patches with steps between them, noise, mixed pixels on some edges and
// a fraction `invalid` of invalid pixels (NaN, +-0, negative, +-inf, denormals); invalid = 1
// gives an all-invalid image. Depths are mostly 0.3 .. 6 m, with rare huge finite values.
std::vector<float> random_depth(std::mt19937_64& rng, const ImageShape& shape, double invalid);

// A random uint8 mask: blobs plus speckle, set pixels hold arbitrary nonzero values.
std::vector<std::uint8_t> random_mask(std::mt19937_64& rng, const ImageShape& shape, double density);

// Bitwise equality; on mismatch the failure names the first differing pixel.
::testing::AssertionResult same_bits(std::span<const float> expected, std::span<const float> actual,
                                     int width);
template <class T>
::testing::AssertionResult same_values(std::span<const T> expected, std::span<const T> actual,
                                       int width) {
  if (expected.size() != actual.size())
    return ::testing::AssertionFailure() << "size " << actual.size() << " != " << expected.size();
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (expected[i] != actual[i]) {
      return ::testing::AssertionFailure()
             << "pixel (" << i % width << ", " << i / width << "): " << +actual[i]
             << " != expected " << +expected[i];
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace cellwatch::testing
