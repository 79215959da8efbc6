#include "tests/kernels/image_kernels_support.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <iterator>
#include <limits>

#include "kernels/simd_targets.h"

namespace cellwatch::testing {

void SimdTargetTest::SetUp() {
  simd::force_target(GetParam());
  ASSERT_EQ(simd::active_target(), GetParam())
      << "dispatch did not switch to " << simd::target_name(GetParam());
}

void SimdTargetTest::TearDown() { simd::force_target(0); }

std::string simd_target_param_name(const ::testing::TestParamInfo<std::int64_t>& info) {
  return simd::target_name(info.param);
}

std::vector<std::int64_t> simd_targets_under_test() { return simd::available_targets(); }

std::vector<ImageShape> stress_shapes(std::mt19937_64& rng, int random) {
  std::vector<ImageShape> shapes = {{1, 1},   {2, 1},   {1, 2},   {3, 3},  {1, 37}, {37, 1},
                                    {1, 130}, {130, 1}, {15, 4},  {16, 3}, {17, 5}, {31, 2},
                                    {33, 3},  {63, 4},  {64, 2},  {65, 3}, {66, 2}, {129, 3},
                                    {160, 120}};
  std::uniform_int_distribution<int> width(1, 200);
  std::uniform_int_distribution<int> height(1, 150);
  for (int i = 0; i < random; ++i) shapes.push_back({width(rng), height(rng)});
  return shapes;
}

std::vector<float> random_depth(std::mt19937_64& rng, const ImageShape& shape, double invalid) {
  std::uniform_real_distribution<double> u(0, 1);
  const int w = shape.width;
  const int h = shape.height;
  // Background plane plus rectangles at other depths: steps of all sizes.
  struct Patch {
    int x0, y0, x1, y1;
    double d, gx, gy;
  };
  std::vector<Patch> patches = {{0, 0, w, h, 1 + 5 * u(rng), (u(rng) - 0.5) * 0.02, (u(rng) - 0.5) * 0.02}};
  const int n_patches = static_cast<int>(u(rng) * 8);
  for (int i = 0; i < n_patches; ++i) {
    const int x0 = static_cast<int>(u(rng) * w);
    const int y0 = static_cast<int>(u(rng) * h);
    patches.push_back({x0, y0, x0 + 1 + static_cast<int>(u(rng) * w / 2),
                       y0 + 1 + static_cast<int>(u(rng) * h / 2), 0.3 + 5 * u(rng),
                       (u(rng) - 0.5) * 0.05, (u(rng) - 0.5) * 0.05});
  }
  const double noise = u(rng) * 0.02;
  std::normal_distribution<double> gauss(0, 1);
  std::vector<float> depth(shape.pixels());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double d = 0;
      for (const Patch& p : patches)
        if (x >= p.x0 && x < p.x1 && y >= p.y0 && y < p.y1) d = p.d + p.gx * (x - p.x0) + p.gy * (y - p.y0);
      depth[static_cast<std::size_t>(y) * w + x] = static_cast<float>(std::max(0.05, d + noise * gauss(rng)));
    }
  }
  // Mixed pixels: some pixels on horizontal steps take a value between their neighbours.
  for (int y = 0; y < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (std::fabs(depth[i - 1] - depth[i + 1]) > 0.2 && u(rng) < 0.5) {
        const double mix = u(rng);
        depth[i] = static_cast<float>(mix * depth[i - 1] + (1 - mix) * depth[i + 1]);
      }
    }
  }
  const float specials[] = {std::numeric_limits<float>::quiet_NaN(),
                            -std::numeric_limits<float>::quiet_NaN(),
                            0.0f,
                            -0.0f,
                            -1.5f,
                            kInf,
                            -kInf,
                            std::numeric_limits<float>::denorm_min(),
                            -std::numeric_limits<float>::denorm_min()};
  std::uniform_int_distribution<std::size_t> pick(0, std::size(specials) - 1);
  for (float& d : depth) {
    if (u(rng) < invalid) {
      d = specials[pick(rng)];
    } else if (u(rng) < 0.001) {
      d = std::numeric_limits<float>::max() / static_cast<float>(1 + 9 * u(rng));  // huge, valid
    } else if (u(rng) < 0.001) {
      d = std::numeric_limits<float>::min();  // smallest normal, valid
    }
  }
  return depth;
}

std::vector<std::uint8_t> random_mask(std::mt19937_64& rng, const ImageShape& shape, double density) {
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> value(1, 255);
  const int w = shape.width;
  const int h = shape.height;
  std::vector<std::uint8_t> mask(shape.pixels(), 0);
  const int blobs = static_cast<int>(u(rng) * 6);
  for (int b = 0; b < blobs; ++b) {
    const double cx = u(rng) * w;
    const double cy = u(rng) * h;
    const double r = 1 + u(rng) * std::max(w, h) / 4.0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) mask[static_cast<std::size_t>(y) * w + x] = 1;
  }
  for (auto& m : mask) {
    if (u(rng) < density) m = m ? 0 : 1;  // speckle and pinholes
    if (m) m = static_cast<std::uint8_t>(value(rng) < 200 ? 1 : value(rng));
  }
  return mask;
}

::testing::AssertionResult same_bits(std::span<const float> expected, std::span<const float> actual,
                                     int width) {
  if (expected.size() != actual.size())
    return ::testing::AssertionFailure() << "size " << actual.size() << " != " << expected.size();
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (std::bit_cast<std::uint32_t>(expected[i]) != std::bit_cast<std::uint32_t>(actual[i])) {
      return ::testing::AssertionFailure()
             << "pixel (" << i % width << ", " << i / width << "): " << actual[i]
             << " != expected " << expected[i] << " (bits differ)";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace cellwatch::testing
