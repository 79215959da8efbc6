#include "kernels/mask_morphology.h"

#include <gtest/gtest.h>

#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/image_kernels_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using Mask = std::vector<std::uint8_t>;
using testing::same_values;

class MaskMorphology : public testing::SimdTargetTest {};
CELLWATCH_INSTANTIATE_FOR_SIMD_TARGETS(MaskMorphology);

constexpr Morphology kOps[] = {Morphology::kErode, Morphology::kDilate, Morphology::kOpen,
                               Morphology::kClose};

Mask run(Morphology op, const Mask& in, ImageShape shape) {
  Mask scratch, simd, ref;
  EXPECT_TRUE(morphology_3x3(op, in, shape, scratch, simd));
  EXPECT_TRUE(reference::morphology_3x3(op, in, shape, scratch, ref));
  EXPECT_TRUE(same_values<std::uint8_t>(ref, simd, shape.width));
  return simd;
}

Mask parse(const char* rows) {
  Mask m;
  for (const char* c = rows; *c; ++c) m.push_back(*c == '#' ? 1 : 0);
  return m;
}

TEST_P(MaskMorphology, OpenRemovesSpecksCloseFillsPinholes) {
  const ImageShape shape{6, 5};
  const Mask speck = parse(
      "#....."
      "...###"
      "..####"
      "...###"
      "......");
  EXPECT_EQ(run(Morphology::kOpen, speck, shape), parse(
      "......"
      "...###"
      "...###"
      "...###"
      "......"));
  const Mask pinhole = parse(
      "######"
      "######"
      "##.###"
      "######"
      "######");
  EXPECT_EQ(run(Morphology::kClose, pinhole, shape), Mask(shape.pixels(), 1));
  // The image border neither erodes nor grows a mask.
  EXPECT_EQ(run(Morphology::kErode, Mask(shape.pixels(), 7), shape), Mask(shape.pixels(), 1));
  EXPECT_EQ(run(Morphology::kDilate, Mask(shape.pixels(), 0), shape), Mask(shape.pixels(), 0));
}

TEST_P(MaskMorphology, MatchReferenceAndMorphologyLaws) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  Mask scratch, out[4], ref, again, complement_in, complement_out;
  const auto shapes = testing::stress_shapes(rng, testing::property_cases(200));
  for (std::size_t i_shape = 0; i_shape < shapes.size(); ++i_shape) {
    const ImageShape& shape = shapes[i_shape];
    const Mask in = i_shape % 10 == 3 ? Mask(shape.pixels(), u(rng) < 0.5 ? 0 : 3)
                               : testing::random_mask(rng, shape, u(rng) * 0.2);
    for (int k = 0; k < 4; ++k) {
      ASSERT_TRUE(morphology_3x3(kOps[k], in, shape, scratch, out[k]));
      ASSERT_TRUE(reference::morphology_3x3(kOps[k], in, shape, scratch, ref));
      ASSERT_TRUE(same_values<std::uint8_t>(ref, out[k], shape.width))
          << "op " << k << " on " << shape.width << "x" << shape.height;
    }
    const Mask& eroded = out[0];
    const Mask& dilated = out[1];
    const Mask& opened = out[2];
    const Mask& closed = out[3];
    for (std::size_t i = 0; i < in.size(); ++i) {
      const int m = in[i] != 0;
      ASSERT_TRUE(eroded[i] <= opened[i] && opened[i] <= m && m <= closed[i] &&
                  closed[i] <= dilated[i])
          << "erode <= open <= mask <= close <= dilate fails at " << i;
    }
    // Duality: erosion is the complement of the dilated complement.
    complement_in.resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) complement_in[i] = in[i] == 0;
    ASSERT_TRUE(morphology_3x3(Morphology::kDilate, complement_in, shape, scratch, complement_out));
    for (std::size_t i = 0; i < in.size(); ++i) ASSERT_EQ(eroded[i], 1 - complement_out[i]);
    // Open and close are idempotent.
    ASSERT_TRUE(morphology_3x3(Morphology::kOpen, opened, shape, scratch, again));
    ASSERT_EQ(again, opened);
    ASSERT_TRUE(morphology_3x3(Morphology::kClose, closed, shape, scratch, again));
    ASSERT_EQ(again, closed);
  }
}

TEST_P(MaskMorphology, RejectBadBuffersAndDoNotAllocateAfterWarmUp) {
  const ImageShape shape{97, 31};
  auto rng = testing::test_rng();
  const Mask in = testing::random_mask(rng, shape, 0.1);
  Mask scratch, out;
  EXPECT_FALSE(morphology_3x3(Morphology::kOpen, in, {97, 30}, scratch, out));
  Mask same = in;
  EXPECT_FALSE(morphology_3x3(Morphology::kErode, same, shape, scratch, same));
  EXPECT_FALSE(morphology_3x3(Morphology::kClose, in, shape, out, out));  // scratch is out
  EXPECT_FALSE(reference::morphology_3x3(Morphology::kClose, in, shape, out, out));
  for (Morphology op : kOps) ASSERT_TRUE(morphology_3x3(op, in, shape, scratch, out));
  const auto allocations = testing::allocation_count();
  for (Morphology op : kOps) ASSERT_TRUE(morphology_3x3(op, in, shape, scratch, out));
  EXPECT_EQ(testing::allocation_count(), allocations);
}

}  // namespace
}  // namespace cellwatch
