#include "sensors/noise_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

Sensor make_sensor(const std::string& name = "cam0") {
  Sensor::Config c;
  c.name = name;
  c.width = 160;
  c.height = 120;
  c.intrinsics = Intrinsics::from_fov(160, 120, 40);
  c.depth_kind = DepthKind::radial;
  c.min_range = 0.2;
  c.max_range = 7.5;
  return Sensor(c);
}

struct Stats {
  double mean = 0, sd = 0;
  int valid = 0, total = 0;
};

Stats stats(const DepthImage& d) {
  Stats s;
  double sum = 0, sum2 = 0;
  for (float x : d.pixels) {
    ++s.total;
    if (std::isnan(x)) continue;
    ++s.valid;
    sum += x;
    sum2 += double(x) * x;
  }
  s.mean = sum / s.valid;
  s.sd = std::sqrt(sum2 / s.valid - s.mean * s.mean);
  return s;
}

// Sample mean and deviation of sigma(d) = sigma + sigma_per_m * d, within statistical tolerance.
TEST(NoiseModel, GaussianMeanAndDeviation) {
  const Sensor s = make_sensor();
  NoiseConfig n;
  n.sigma = 0.01;
  n.sigma_per_m = 0.005;
  DepthImage scratch;
  for (double d0 : {0.5, 3.0, 7.0}) {
    for (int frame = 0; frame < 5; ++frame) {
      DepthImage d(160, 120, static_cast<float>(d0));
      apply_noise(n, s, 1, frame, d, scratch);
      const Stats st = stats(d);
      const double sigma = 0.01 + 0.005 * d0;
      EXPECT_EQ(st.valid, st.total);
      // 5 standard errors: mean se = sigma / sqrt(n), deviation se ~ sigma / sqrt(2n).
      EXPECT_NEAR(st.mean, d0, 5 * sigma / std::sqrt(st.valid));
      EXPECT_NEAR(st.sd, sigma, 5 * sigma / std::sqrt(2.0 * st.valid));
    }
  }
}

TEST(NoiseModel, DropoutRate) {
  const Sensor s = make_sensor();
  NoiseConfig n;
  n.dropout = 0.1;
  DepthImage scratch;
  for (int frame = 0; frame < 5; ++frame) {
    DepthImage d(160, 120, 2.0f);
    apply_noise(n, s, 7, frame, d, scratch);
    const Stats st = stats(d);
    const double rate = 1.0 - double(st.valid) / st.total;
    EXPECT_NEAR(rate, 0.1, 5 * std::sqrt(0.1 * 0.9 / st.total));
    EXPECT_FLOAT_EQ(static_cast<float>(st.mean), 2.0f);  // survivors untouched
  }
}

TEST(NoiseModel, OutliersAreUniformInRange) {
  const Sensor s = make_sensor();
  NoiseConfig n;
  n.outliers = 0.2;
  DepthImage scratch;
  int bins[5] = {0, 0, 0, 0, 0};
  int count = 0, total = 0;
  for (int frame = 0; frame < 5; ++frame) {
    DepthImage d(160, 120, kInvalidDepth);  // no returns at all: outliers are phantom returns
    apply_noise(n, s, 3, frame, d, scratch);
    for (float x : d.pixels) {
      ++total;
      if (std::isnan(x)) continue;
      ASSERT_TRUE(s.in_range(x));
      ++count;
      ++bins[std::min(4, static_cast<int>((x - 0.2) / 7.3 * 5))];
    }
  }
  EXPECT_NEAR(double(count) / total, 0.2, 5 * std::sqrt(0.2 * 0.8 / total));
  for (int b : bins) EXPECT_NEAR(b, count / 5.0, 5 * std::sqrt(count / 5.0));
}

// Flying pixels: only at depth edges, always between the two surfaces' depths.
TEST(NoiseModel, FlyingPixelsMixForegroundAndBackgroundAtEdges) {
  const Sensor s = make_sensor();
  NoiseConfig n;
  n.flying_pixels = 0.5;
  DepthImage scratch;
  int edge = 0, mixed = 0;
  for (int frame = 0; frame < 4; ++frame) {
    DepthImage d(160, 120, 5.0f);
    for (int v = 0; v < 120; ++v)
      for (int u = 0; u < 80; ++u) d.at(u, v) = 2.0f;
    for (int v = 0; v < 120; ++v) d.at(150, v) = kInvalidDepth;  // edges against no return: untouched
    apply_noise(n, s, 11, frame, d, scratch);
    for (int v = 0; v < 120; ++v)
      for (int u = 0; u < 160; ++u) {
        const float x = d.at(u, v);
        const bool at_edge = u == 79 || u == 80;
        if (!at_edge) {
          if (u == 150)
            EXPECT_TRUE(std::isnan(x));
          else
            EXPECT_EQ(x, u < 80 ? 2.0f : 5.0f) << u << "," << v;
          continue;
        }
        ++edge;
        if (x != (u < 80 ? 2.0f : 5.0f)) {
          ++mixed;
          EXPECT_GT(x, 2.0f);
          EXPECT_LT(x, 5.0f);
        }
      }
  }
  EXPECT_NEAR(double(mixed) / edge, 0.5, 5 * std::sqrt(0.25 / edge));
}

TEST(NoiseModel, DeterministicPerSeedSensorAndFrame) {
  NoiseConfig n;
  n.sigma = 0.02;
  n.dropout = 0.05;
  n.outliers = 0.01;
  n.flying_pixels = 0.5;
  DepthImage scratch;
  auto noisy = [&](uint64_t seed, const std::string& name, int frame) {
    DepthImage d(160, 120, 3.0f);
    for (int u = 0; u < 40; ++u) d.at(u, 5) = 1.0f;
    apply_noise(n, make_sensor(name), seed, frame, d, scratch);
    return d;
  };
  auto same = [](const DepthImage& a, const DepthImage& b) {
    for (size_t i = 0; i < a.size(); ++i)
      if (!(a.pixels[i] == b.pixels[i] || (std::isnan(a.pixels[i]) && std::isnan(b.pixels[i])))) return false;
    return true;
  };
  const DepthImage ref = noisy(1, "cam0", 4);
  EXPECT_TRUE(same(ref, noisy(1, "cam0", 4)));
  EXPECT_FALSE(same(ref, noisy(2, "cam0", 4)));
  EXPECT_FALSE(same(ref, noisy(1, "cam1", 4)));
  EXPECT_FALSE(same(ref, noisy(1, "cam0", 5)));
  // No noise configured: the image is untouched.
  DepthImage clean(4, 4, 1.5f);
  apply_noise(NoiseConfig{}, make_sensor(), 1, 0, clean, scratch);
  for (float x : clean.pixels) EXPECT_EQ(x, 1.5f);
}

TEST(NoiseModel, ValidationNamesSensorAndValue) {
  NoiseConfig n;
  n.dropout = 1.5;
  EXPECT_EQ(testing::error_of([&] { validate(n, "cam2"); }), "sensor 'cam2': noise dropout must be in [0, 1], got 1.5");
  n = {};
  n.sigma = -0.1;
  EXPECT_EQ(testing::error_of([&] { validate(n, "cam2"); }),
            "sensor 'cam2': noise sigma must be non-negative, got -0.1");
}

}  // namespace
}  // namespace cellwatch
