#include "sensors/surveilled_space.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

Sensor square_sensor(const std::string& name, DepthKind kind, const Vec3& position, const Vec3& target, double fov_deg,
                     double min_range, double max_range) {
  Sensor::Config c;
  c.name = name;
  c.width = 64;
  c.height = 64;
  c.intrinsics = Intrinsics::from_fov(64, 64, fov_deg, fov_deg);
  c.depth_kind = kind;
  c.min_range = min_range;
  c.max_range = max_range;
  c.X_WS = look_at(position, target, {0, 1, 0});
  return Sensor(c);
}

const Aabb kHuge = Aabb::from_min_max({-100, -100, -100}, {100, 100, 100});
// S ends at the outermost pixel centres: of a 64-pixel aperture, 63 pixel widths remain.
constexpr double kSampled = 63.0 / 64.0;

TEST(SurveilledSpace, OneSensorInAHugeBoxIsItsFrustum) {
  // 90 degree square planar pyramid from z = 1 to z = 5: frustum volume (1/3)(A_far h_far - A_near h_near).
  const Sensor s = square_sensor("a", DepthKind::planar, {0, 0, 0}, {0, 0, 1}, 90, 1, 5);
  const SurveilledSpace space(std::vector<Sensor>{s}, kHuge);
  EXPECT_NEAR(space.volume(), kSampled * kSampled * (100.0 * 5 - 4.0 * 1) / 3, 1e-6);
  EXPECT_NEAR(space.bounds().max.z, 5, 1e-6);
  EXPECT_NEAR(space.bounds().max.x, 5 * kSampled, 1e-6);
}

TEST(SurveilledSpace, ABoxInsideTheFrustumIsTheBox) {
  const Sensor s = square_sensor("a", DepthKind::radial, {0, 0, -10}, {0, 0, 0}, 60, 0.5, 30);
  const Aabb box = Aabb::from_min_max({-1, -2, -1}, {1, 2, 3});
  const SurveilledSpace space(std::vector<Sensor>{s}, box);
  EXPECT_NEAR(space.volume(), box.volume(), 1e-6);
  EXPECT_NEAR(norm(space.bounds().min - box.min), 0, 1e-6);
  EXPECT_NEAR(norm(space.bounds().max - box.max), 0, 1e-6);
}

// Two 90-degree sensors facing each other 10 m apart: S is the square bipyramid between them
// (apexes at the sensors, 10 x 10 m square at the middle) minus the two tips cut by the near caps.
TEST(SurveilledSpace, OpposingSensorsGiveABipyramid) {
  const Sensor a = square_sensor("a", DepthKind::planar, {0, 0, -5}, {0, 0, 0}, 90, 0.1, 20);
  const Sensor b = square_sensor("b", DepthKind::planar, {0, 0, 5}, {0, 0, 0}, 90, 0.1, 20);
  const SurveilledSpace space(std::vector<Sensor>{a, b}, kHuge);
  const double tip = 0.2 * 0.2 * 0.1 / 3;
  EXPECT_NEAR(space.volume(), kSampled * kSampled * (2 * 100.0 * 5 / 3 - 2 * tip), 1e-6);
  EXPECT_NEAR(space.bounds().max.x, 5 * kSampled, 1e-6);
  EXPECT_NEAR(space.bounds().min.z, -4.9, 1e-6);
  EXPECT_EQ(space.polytope().validate(1e-9), "");
}

// Seen between pixel-centre rays: inside the outermost pixel centres, in range.
bool sampled(const Sensor& s, const Vec3& p) {
  double u, v, depth;
  return s.project(p, u, v, depth) && u >= 0 && v >= 0 && u <= s.width() - 1 && v <= s.height() - 1 &&
         s.in_range(depth);
}

// Planar sensors: S contains exactly the points in the clip box every sensor sees between its
// pixel-centre rays.
TEST(SurveilledSpace, ContainsExactlyWhatEverySensorSees) {
  auto rng = testing::test_rng();
  for (int i = 0; i < testing::property_cases(30); ++i) {
    std::vector<Sensor> sensors;
    for (int k = 0; k < 1 + i % 4; ++k) sensors.push_back(testing::random_sensor(rng, DepthKind::planar, 16, 12));
    const Aabb box = Aabb::from_center_size(testing::uniform_vec3(rng, -0.3, 0.3), testing::uniform_vec3(rng, 0.5, 3));
    const SurveilledSpace space(sensors, box);
    EXPECT_EQ(space.polytope().validate(1e-7), "");
    const Aabb sample = box.inflated(0.2);
    int inside = 0;
    for (int k = 0; k < 2000; ++k) {
      const Vec3 p{testing::uniform(rng, sample.min.x, sample.max.x), testing::uniform(rng, sample.min.y, sample.max.y),
                   testing::uniform(rng, sample.min.z, sample.max.z)};
      bool seen = box.contains(p);
      for (const Sensor& s : sensors) seen = seen && sampled(s, p);
      const double margin = space.polytope().max_plane_distance(p);
      if (std::fabs(margin) < 1e-7) continue;  // on the boundary
      EXPECT_EQ(seen, margin < 0);
      inside += seen ? 1 : 0;
    }
    EXPECT_GT(inside, 0);
  }
}

TEST(SurveilledSpace, EmptyIsAnErrorNamingTheSensors) {
  const Sensor a = square_sensor("left", DepthKind::planar, {0, 0, 0}, {-1, 0, 0}, 60, 0.1, 5);
  const Sensor b = square_sensor("right", DepthKind::planar, {0, 0, 0}, {1, 0, 0}, 60, 0.1, 5);
  EXPECT_EQ(testing::error_of([&] {
              SurveilledSpace(std::vector<Sensor>{a, b}, kHuge);
            }),
            "surveilled space is empty: the clip box [-100, -100, -100] .. [100, 100, 100] and the visible volumes of "
            "sensors 'left', 'right' have no common volume (sensor 'right' removes the rest)");
  EXPECT_EQ(testing::error_of([&] {
              SurveilledSpace(std::vector<Sensor>{a}, Aabb::from_min_max({1, 1, 1}, {2, 2, 2}));
            }),
            "surveilled space is empty: the clip box [1, 1, 1] .. [2, 2, 2] and the visible volumes of sensors 'left' "
            "have no common volume");
  EXPECT_EQ(testing::error_of([&] { SurveilledSpace(std::vector<Sensor>{a}, Aabb{}); }),
            "surveilled space: the clip box [inf, inf, inf] .. [-inf, -inf, -inf] is empty");
}

}  // namespace
}  // namespace cellwatch
