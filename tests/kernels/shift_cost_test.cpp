#include "kernels/shift_cost.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/kernels/allocation_counter.h"
#include "tests/kernels/image_kernels_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::kInf;

class ShiftCost : public testing::SimdTargetTest {};
CELLWATCH_INSTANTIATE_FOR_SIMD_TARGETS(ShiftCost);

// A frame, a reference near it (shifted by a pixel in places, +inf where not learned), tolerances
// (0 where not stable) and known ids in blobs.
struct Case {
  ImageShape shape;
  std::vector<float> depth, ref, inv_tol;
  std::vector<std::int32_t> ids;
};

Case random_case(std::mt19937_64& rng, const ImageShape& shape) {
  std::uniform_real_distribution<double> u(0, 1);
  Case c{shape, testing::random_depth(rng, shape, 0.2 * u(rng)), {}, {}, {}};
  const double unlearned = 0.2 * u(rng), unstable = 0.3 * u(rng), noise = 0.05 * u(rng);
  const auto known = testing::random_mask(rng, shape, 0.3 * u(rng));
  c.ref.resize(shape.pixels());
  c.inv_tol.resize(shape.pixels());
  c.ids.resize(shape.pixels());
  for (std::size_t p = 0; p < c.ref.size(); ++p) {
    const std::size_t q = u(rng) < 0.3 && p + 1 < c.ref.size() ? p + 1 : p;
    const float d = c.depth[q];
    c.ref[p] = u(rng) < unlearned || !std::isfinite(d) ? kInf : d + static_cast<float>(noise * (u(rng) - 0.5));
    c.inv_tol[p] = u(rng) < unstable ? 0.0f : static_cast<float>(1 / (0.005 + 0.05 * u(rng)));
    c.ids[p] = known[p] != 0 ? static_cast<std::int32_t>(u(rng) * 4) : -1;
  }
  return c;
}

ShiftCostInput input(const Case& c, bool with_ids, int stride) {
  return {c.shape, c.depth, c.ref, c.inv_tol, with_ids ? std::span<const std::int32_t>(c.ids) : std::span<const std::int32_t>(),
          -1, 0.2f, 9.0f, stride};
}

TEST_P(ShiftCost, MatchesTheReference) {
  auto rng = testing::test_rng();
  const auto shapes = testing::stress_shapes(rng, testing::property_cases(30));
  int compared = 0;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const Case c = random_case(rng, shapes[i]);
    for (int stride : {1, 3}) {
      for (bool with_ids : {false, true}) {
        ShiftCosts simd, ref;
        ASSERT_TRUE(shift_costs(input(c, with_ids, stride), simd));
        ASSERT_TRUE(reference::shift_costs(input(c, with_ids, stride), ref));
        ASSERT_EQ(simd.compared, ref.compared) << shapes[i].width << "x" << shapes[i].height;
        for (int k = 0; k < 9; ++k)  // float costs summed in another order
          ASSERT_NEAR(simd.cost[k], ref.cost[k], 1e-5 * (1 + ref.cost[k])) << "shift " << k;
        compared += ref.compared;
      }
    }
  }
  EXPECT_GT(compared, 0);
}

// Hand-checked: a 5x4 frame against itself and against itself shifted one pixel right.
TEST_P(ShiftCost, OwnAndShiftedReference) {
  const ImageShape shape{5, 4};
  std::vector<float> depth(shape.pixels()), same(shape.pixels()), right(shape.pixels());
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 5; ++u) depth[v * 5 + u] = 1.0f + 0.5f * static_cast<float>(u);
  same = depth;
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 5; ++u) right[v * 5 + u] = u + 1 < 5 ? depth[v * 5 + u + 1] : kInf;  // ref(u) = frame(u+1)
  const std::vector<float> inv(shape.pixels(), 10.0f);  // tolerance 0.1 m: a 0.5 m step costs 1
  ShiftCosts a, b;
  ASSERT_TRUE(shift_costs({shape, depth, same, inv, {}, -1, 0.2f, 9.0f, 1}, a));
  EXPECT_EQ(a.compared, 6);  // interior pixels of 5x4
  EXPECT_DOUBLE_EQ(a.cost[4], 0);
  EXPECT_DOUBLE_EQ(a.cost[3], 6);  // du = -1: every pixel 0.5 m off, truncated to 1
  ASSERT_TRUE(shift_costs({shape, depth, right, inv, {}, -1, 0.2f, 9.0f, 1}, b));
  EXPECT_DOUBLE_EQ(b.cost[3], 0);  // the reference one pixel right fits du = -1 exactly
  EXPECT_DOUBLE_EQ(b.cost[4], 6);
  // A known id anywhere in a pixel's window removes it; a bad buffer does nothing.
  std::vector<std::int32_t> ids(shape.pixels(), -1);
  ids[0] = 2;
  ASSERT_TRUE(shift_costs({shape, depth, same, inv, ids, -1, 0.2f, 9.0f, 1}, a));
  EXPECT_EQ(a.compared, 5);
  EXPECT_FALSE(shift_costs({shape, depth, std::span<const float>(same).first(3), inv, {}, -1, 0.2f, 9.0f, 1}, a));
}

TEST_P(ShiftCost, CountInRangeMatchesTheReferenceWithoutAllocating) {
  auto rng = testing::test_rng();
  const auto shapes = testing::stress_shapes(rng, testing::property_cases(20));
  for (const ImageShape& shape : shapes) {
    const auto depth = testing::random_depth(rng, shape, 0.3);
    const std::uint64_t before = testing::allocation_count();
    const int n = count_in_range(depth, 0.21f, 9.0f);
    EXPECT_EQ(testing::allocation_count(), before);
    ASSERT_EQ(n, reference::count_in_range(depth, 0.21f, 9.0f));
  }
}

}  // namespace
}  // namespace cellwatch
