#include "engine/velocity_limit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sensors/config_error.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

TEST(VelocityLimit, LogarithmicMapEndpointsAndMidpoint) {
  VelocityLimit::Config c;
  c.stop_distance = 0.1;
  c.full_speed_distance = 1.0;
  const VelocityLimit v(c);
  EXPECT_EQ(v.log_scale(0.05), 0);
  EXPECT_EQ(v.log_scale(0.1), 0);
  EXPECT_EQ(v.log_scale(1.0), 1);
  EXPECT_EQ(v.log_scale(7.0), 1);
  // Geometric mean of the two distances maps to one half.
  EXPECT_NEAR(v.log_scale(std::sqrt(0.1 * 1.0)), 0.5, 1e-12);
  EXPECT_EQ(v.log_scale(std::numeric_limits<double>::quiet_NaN()), 0);
}

TEST(VelocityLimit, SsmSpeedSolvesTheSeparationEquation) {
  const VelocityLimit::Config c;  // defaults
  const VelocityLimit v(c);
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> dist(0, 4);
  const double k = c.human_speed * (c.reaction_time + c.stopping_time) + c.intrusion_distance +
                   c.human_uncertainty + c.robot_uncertainty;
  for (int i = 0; i < testing::property_cases(2000); ++i) {
    const double d = dist(rng);
    const double s = v.ssm_speed(d);
    ASSERT_GE(s, 0);
    ASSERT_LE(s, c.max_speed);
    const double sp = s * s / (2 * c.braking_deceleration) + s * c.reaction_time + k;
    if (s > 0 && s < c.max_speed) {
      EXPECT_NEAR(sp, d, 1e-9);  // on the boundary: S_p(v) == d
    } else if (s == 0) {
      EXPECT_LE(d, k + 1e-12);
    } else {
      EXPECT_LE(sp, d + 1e-9);  // capped at max_speed, still separated
    }
  }
  EXPECT_EQ(v.ssm_speed(std::numeric_limits<double>::infinity()), c.max_speed);
}

TEST(VelocityLimit, RiseIsRateLimitedFallIsImmediateUnsafeIsZero) {
  VelocityLimit::Config c;
  c.max_scale_rate = 1.0;
  VelocityLimit v(c);
  const double far = 10.0, dt = 0.1;
  double scale = 0;
  for (int i = 1; i <= 5; ++i) {
    scale = v.update(far, dt, true).log_scale;
    EXPECT_NEAR(scale, 0.1 * i, 1e-12);
  }
  const auto near = v.update(0.2, dt, true);  // falls at once
  EXPECT_NEAR(near.log_scale, v.log_scale(0.2), 1e-12);
  EXPECT_LE(near.scale, near.log_scale);
  EXPECT_LE(near.scale, near.ssm_speed_mps / c.max_speed + 1e-15);
  const auto unsafe = v.update(far, dt, false);
  EXPECT_EQ(unsafe.scale, 0);
  EXPECT_EQ(unsafe.ssm_speed_mps, 0);
  EXPECT_NEAR(v.update(far, dt, true).log_scale, 0.1, 1e-12);  // ramps up again from zero
}

TEST(VelocityLimit, RejectsInconsistentConfig) {
  VelocityLimit::Config c;
  c.full_speed_distance = c.stop_distance;
  EXPECT_THROW(VelocityLimit{c}, ConfigError);
  c = {};
  c.braking_deceleration = 0;
  try {
    VelocityLimit{c};
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("braking_deceleration"), std::string::npos);
  }
}

}  // namespace
}  // namespace cellwatch
