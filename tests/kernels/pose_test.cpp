#include "kernels/pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/support/property.h"

namespace cellwatch {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Pose, RpyMatchesElementaryRotations) {
  // Yaw 90 degrees maps x to y; pitch 90 maps z to x; roll 90 maps y to z.
  expect_near(Mat3::from_rpy(0, 0, kPi / 2) * Vec3{1, 0, 0}, {0, 1, 0}, 1e-15);
  expect_near(Mat3::from_rpy(0, kPi / 2, 0) * Vec3{0, 0, 1}, {1, 0, 0}, 1e-15);
  expect_near(Mat3::from_rpy(kPi / 2, 0, 0) * Vec3{0, 1, 0}, {0, 0, 1}, 1e-15);
  // Composition order: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Mat3 r = Mat3::from_rpy(0.3, -0.7, 1.9);
  const Mat3 composed = Mat3::from_axis_angle({0, 0, 1}, 1.9) * Mat3::from_axis_angle({0, 1, 0}, -0.7) *
                        Mat3::from_axis_angle({1, 0, 0}, 0.3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.m[i][j], composed.m[i][j], 1e-14);
}

TEST(Pose, RandomRoundTrips) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> angle(-kPi, kPi), half(-kPi / 2 + 1e-3, kPi / 2 - 1e-3), pos(-5, 5);
  for (int i = 0; i < testing::property_cases(1000); ++i) {
    const Vec3 rpy{angle(rng), half(rng), angle(rng)};
    const Mat3 r = Mat3::from_rpy(rpy.x, rpy.y, rpy.z);
    EXPECT_LT(r.orthonormality_error(), 1e-14);
    expect_near(r.to_rpy(), rpy, 1e-9);
    const Pose X{r, {pos(rng), pos(rng), pos(rng)}};
    const Vec3 p{pos(rng), pos(rng), pos(rng)};
    expect_near(X.inverse() * (X * p), p, 1e-12);
    expect_near((X * X.inverse()).t, {}, 1e-12);
  }
}

TEST(Pose, OrthonormalityErrorDetectsScaleAndShear) {
  Mat3 r = Mat3::identity();
  EXPECT_EQ(r.orthonormality_error(), 0.0);
  r.m[0][0] = 1.01;
  EXPECT_NEAR(r.orthonormality_error(), 0.0201, 1e-12);
  Mat3 reflect = Mat3::identity();
  reflect.m[2][2] = -1;
  EXPECT_NEAR(reflect.orthonormality_error(), 2.0, 1e-12);
}

}  // namespace
}  // namespace cellwatch
