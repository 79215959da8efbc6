// Safety zones: inflated link hulls at lookahead configurations, and swept zones between two.
#include "robot/safety_zones.h"

#include <gtest/gtest.h>

#include <numbers>

#include "robot/model_library.h"
#include "robot/trajectory.h"
#include "tests/robot/robot_test_util.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::rx160;

// A point within `margin` of link l (a link-frame surface sample plus an offset), in the world.
Vec3 near_link_point(const RobotModel& m, int l, const Pose& X_WL, double margin, std::mt19937_64& rng) {
  const Link& link = m.link(l);
  std::uniform_int_distribution<size_t> pick(0, link.shapes.size() - 1);
  const CollisionShape& s = link.shapes[pick(rng)];
  std::uniform_real_distribution<double> u(0, 1);
  return X_WL * (s.X_LS * testing::random_point_of_shape(s.shape, rng)) + margin * std::cbrt(u(rng)) * testing::random_unit(rng);
}

class SafetyZonesBySimplification : public ::testing::TestWithParam<double> {};

TEST_P(SafetyZonesBySimplification, OneInflatedHullPerLinkAndConfiguration) {
  const RobotModel& m = rx160();
  SafetyZoneGenerator gen(m, {.margin = 0.05, .simplify_tolerance = GetParam()});
  EXPECT_LE(gen.excess_bound(), 0.05 * (unit_ball_cover(kInflationSubdivisions).circumradius - 1) + 1.08 * GetParam());
  auto rng = testing::test_rng();
  const Pose X_WB = Pose::from_rpy({1, 2, 0.1}, {0, 0, 0.7});
  JointConfigurations configs;
  configs.resize(5, m.dof());
  for (int k = 0; k < 5; ++k) {
    const auto q = testing::random_q(m, rng);
    std::copy(q.begin(), q.end(), configs[k].begin());
  }
  SafetyZones zones;
  gen.generate(configs, X_WB, zones);
  const int links = static_cast<int>(gen.zone_links().size());
  ASSERT_EQ(zones.size(), 5 * links);
  for (int z = 0; z < zones.size(); ++z) {
    const ZoneSource src = zones.sources[z];
    EXPECT_EQ(src.config, z / links);
    EXPECT_EQ(src.link, gen.zone_links()[z % links]);
    const auto X = m.link_poses(configs[src.config], X_WB);
    for (int i = 0; i < testing::property_cases(300); ++i) {
      const Vec3 p = near_link_point(m, src.link, X[src.link], 0.05, rng);
      ASSERT_TRUE(zones.zones[z].contains(p, 1e-9)) << "zone " << z;
    }
    EXPECT_NEAR(zones.zones[z].volume(), gen.inflated_hull(src.link).volume(), 1e-9);
    EXPECT_POSE_NEAR(zones.X_WL[z], X[src.link], 1e-15);
  }
  SafetyZones poses_only;
  gen.generate(configs, X_WB, poses_only, false);
  EXPECT_EQ(poses_only.size(), zones.size());
  EXPECT_TRUE(poses_only.zones.empty());
  for (int z = 0; z < zones.size(); ++z) EXPECT_POSE_NEAR(poses_only.X_WL[z], zones.X_WL[z], 0);
  // Warm: a second generation reuses every buffer.
  std::vector<const Vec3*> storage;
  for (const auto& z : zones.zones) storage.push_back(z.vertices().data());
  const ConvexPolytope* zone_storage = zones.zones.data();
  gen.generate(configs, Pose::identity(), zones);
  EXPECT_EQ(zones.zones.data(), zone_storage);
  for (int z = 0; z < zones.size(); ++z) EXPECT_EQ(zones.zones[z].vertices().data(), storage[z]);
}

INSTANTIATE_TEST_SUITE_P(ExactAndSimplified, SafetyZonesBySimplification, ::testing::Values(0.0, 0.02));

TEST(SafetyZones, NonFiniteConfigurationsGiveEmptyZones) {
  const RobotModel m = load_builtin_robot("rx130");
  SafetyZoneGenerator gen(m, {});
  JointConfigurations configs;
  configs.resize(2, m.dof());
  for (int j = 0; j < m.dof(); ++j) configs[0][j] = 0, configs[1][j] = 0;
  configs[1][3] = std::nan("");
  SafetyZones zones;
  gen.generate(configs, Pose::identity(), zones);
  ASSERT_EQ(zones.size(), 12);  // 6 moving links (the base has no zone) x 2 configurations
  EXPECT_FALSE(zones.zones[0].empty());
  EXPECT_TRUE(zones.zones[6].empty());
  EXPECT_TRUE(std::isnan(zones.X_WL[6].t.x));
}

TEST(SafetyZones, StaticLinksGetZonesOnlyOnRequest) {
  const RobotModel m = load_builtin_robot("rx130");
  const SafetyZoneGenerator moving(m, {});
  const SafetyZoneGenerator all(m, {.static_links = true});
  EXPECT_EQ(all.zone_links().size(), m.geometry_links().size());
  ASSERT_EQ(moving.zone_links().size() + 1, m.geometry_links().size());
  EXPECT_EQ(m.link(m.geometry_links()[0]).parent_joint, -1);  // the root: no joint moves it
  EXPECT_EQ(moving.zone_links()[0], m.geometry_links()[1]);
}

TEST(SafetyZones, SweptZoneContainsTheLinkAllAlongTheMotion) {
  const RobotModel& m = rx160();
  const double margin = 0.03;
  SafetyZoneGenerator gen(m, {.margin = margin, .sweep_tolerance = 0.01});
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> step(-0.6, 0.6), u(0, 1);
  ConvexPolytope swept;
  for (int c = 0; c < testing::property_cases(8); ++c) {
    const auto qa = testing::random_q(m, rng);
    std::vector<double> qb = qa;
    for (double& v : qb) v += step(rng);
    const int l = m.geometry_links()[1 + c % 6];
    const SweptZoneResult r = gen.swept_zone(l, qa, qb, Pose::identity(), swept);
    ASSERT_EQ(r.status, HullStatus::ok);
    EXPECT_GE(r.samples, 2);
    EXPECT_LE(r.deviation_bound, 0.01 + 1e-12);
    // Dense check: at random times along the motion, points within the margin of the link.
    for (int i = 0; i < testing::property_cases(1000); ++i) {
      const double s = u(rng);
      std::vector<double> q(m.dof());
      for (int j = 0; j < m.dof(); ++j) q[j] = qa[j] + s * (qb[j] - qa[j]);
      const Vec3 p = near_link_point(m, l, m.link_poses(q)[l], margin, rng);
      ASSERT_TRUE(swept.contains(p, 1e-9)) << "case " << c << " s " << s << " outside by " << swept.max_plane_distance(p);
    }
  }
  // A motion needing more samples than allowed fails instead of under-sampling.
  SafetyZoneGenerator tight(m, {.margin = margin, .sweep_tolerance = 1e-4, .max_sweep_samples = 4});
  const std::vector<double> qa(6, 0.0), qb{1, 1, 1, 1, 1, 1};
  EXPECT_EQ(tight.swept_zone(m.geometry_links()[6], qa, qb, Pose::identity(), swept).status, HullStatus::failed);
  EXPECT_TRUE(swept.empty());
}

TEST(SafetyZones, GenerateSweptCoversTheMotionBetweenConfigurations) {
  // Configuration 0's zones as generate() makes them; zone k >= 1 holds the link within the
  // margin all along the joint-linear motion from configuration k - 1 to k (dense check).
  const RobotModel& m = rx160();
  const double margin = 0.05;
  SafetyZoneGenerator gen(m, {.margin = margin, .sweep_tolerance = 0.01});
  auto rng = testing::test_rng();
  // Large steps need hulls; small ones (points move at most 2 tolerances) use the two samples.
  std::uniform_real_distribution<double> u(0, 1);
  const int count = 4;
  JointConfigurations configs;
  for (const double size : {0.4, 0.003}) {
  std::uniform_real_distribution<double> step(-size, size);
  configs.resize(count, m.dof());
  auto q = testing::random_q(m, rng);
  for (int k = 0; k < count; ++k) {
    std::copy(q.begin(), q.end(), configs[k].begin());
    for (double& v : q) v += step(rng);
  }
  const Pose X_WB = Pose::from_rpy({0.5, -1, 0.2}, {0, 0, 0.3});
  SafetyZones zones, plain;
  ASSERT_EQ(gen.generate_swept(configs, X_WB, zones), -1);
  gen.generate(configs, X_WB, plain);
  const int links = static_cast<int>(gen.zone_links().size());
  ASSERT_EQ(zones.size(), count * links);
  // Configuration 0: the plain zone, or (small first step) the link inflated by margin + tolerance.
  for (int z = 0; z < links; ++z) EXPECT_GE(zones.zones[z].volume(), plain.zones[z].volume() - 1e-9);
  for (int z = links; z < zones.size(); ++z) {
    const ZoneSource src = zones.sources[z];
    for (int i = 0; i < testing::property_cases(400); ++i) {
      const double s = u(rng);
      std::vector<double> qs(m.dof());
      for (int j = 0; j < m.dof(); ++j) qs[j] = configs[src.config - 1][j] + s * (configs[src.config][j] - configs[src.config - 1][j]);
      const Vec3 p = near_link_point(m, src.link, m.link_poses(qs, X_WB)[src.link], margin, rng);
      ASSERT_TRUE(zones.zones[z].contains(p, 1e-9)) << "zone " << z << " s " << s << " outside by "
                                                   << zones.zones[z].max_plane_distance(p);
    }
  }
  }
  // Too many samples needed: the zone is empty and its index is returned.
  SafetyZoneGenerator tight(m, {.margin = margin, .sweep_tolerance = 1e-4, .max_sweep_samples = 4});
  for (int k = 1; k < count; ++k)
    for (int j = 0; j < m.dof(); ++j) configs[k][j] = configs[k - 1][j] + 0.4;
  SafetyZones zones;
  const int failed = tight.generate_swept(configs, Pose::identity(), zones);
  ASSERT_GE(failed, static_cast<int>(tight.zone_links().size()));
  EXPECT_TRUE(zones.zones[failed].empty());
}

TEST(SafetyZones, GenerateSweptRefitsAreTheFreshHulls) {
  // Cycle after cycle the lookahead window moves along the trajectory, and most swept hulls are
  // refits of the last cycle's (kernels/hull_template.h). Each zone must be the hull a generator
  // without history builds: the same volume, each one's vertices inside the other.
  const RobotModel m = load_builtin_robot("rx130");
  const SafetyZoneOptions options{.margin = 0.25};
  SafetyZoneGenerator gen(m, options);
  const Trajectory tr({{0.0, {2.17, 0.25, 0.95, 0.0, 1.94, 0.0}},
                       {2.5, {1.57, 0.10, 0.95, 0.0, 2.09, 0.0}},
                       {5.0, {0.97, 0.25, 0.95, 0.0, 1.94, 0.0}}});
  const Pose X_WB = Pose::translation({2.0, 2.0, 0.0});
  JointConfigurations configs;
  SafetyZones zones, fresh_zones;
  int refits = 0;
  for (int frame = 0; frame < testing::property_cases(24); ++frame) {
    tr.lookahead(frame / 15.0, {10, 0.05}, configs);
    ASSERT_EQ(gen.generate_swept(configs, X_WB, zones), -1);
    refits += gen.last_refitted_hulls();
    SafetyZoneGenerator fresh(m, options);
    ASSERT_EQ(fresh.generate_swept(configs, X_WB, fresh_zones), -1);
    ASSERT_EQ(fresh.last_refitted_hulls(), 0);
    ASSERT_EQ(zones.size(), fresh_zones.size());
    for (int z = 0; z < zones.size(); ++z) {
      const ConvexPolytope& a = zones.zones[z];
      const ConvexPolytope& b = fresh_zones.zones[z];
      EXPECT_NEAR(a.volume(), b.volume(), 1e-9 * b.volume()) << "frame " << frame << " zone " << z;
      for (const Vec3& v : a.vertices()) ASSERT_TRUE(b.contains(v, 1e-9)) << "frame " << frame << " zone " << z;
      for (const Vec3& v : b.vertices()) ASSERT_TRUE(a.contains(v, 1e-9)) << "frame " << frame << " zone " << z;
    }
  }
  EXPECT_GT(refits, 0);
}

TEST(SafetyZones, OptionErrors) {
  const RobotModel& m = rx160();
  EXPECT_EQ(testing::error_of([&] { SafetyZoneGenerator(m, {.margin = -0.1}); }),
            "safety margin must be finite and >= 0, got -0.100000");
  EXPECT_EQ(testing::error_of([&] { SafetyZoneGenerator(m, {.margin = 0.1, .sweep_tolerance = 0}); }),
            "sweep tolerance must be finite and > 0, got 0.000000");
}

}  // namespace
}  // namespace cellwatch
