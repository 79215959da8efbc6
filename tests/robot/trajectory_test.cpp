// Trajectory interpolation, holding and looping, lookahead sampling and validation errors.
#include "robot/trajectory.h"

#include <gtest/gtest.h>

#include "robot/model_library.h"
#include "tests/robot/robot_test_util.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

std::vector<double> at(const Trajectory& tr, double t) {
  std::vector<double> q(tr.dof());
  tr.sample(t, q);
  return q;
}

TEST(Trajectory, InterpolatesLinearlyAndHoldsTheEnds) {
  const Trajectory tr({{1.0, {0, 10}}, {2.0, {1, 20}}, {4.0, {-1, 20}}});
  EXPECT_EQ(tr.dof(), 2);
  EXPECT_EQ(at(tr, 0.0), (std::vector<double>{0, 10}));   // before the start: the first waypoint
  EXPECT_EQ(at(tr, 1.0), (std::vector<double>{0, 10}));
  EXPECT_EQ(at(tr, 1.25), (std::vector<double>{0.25, 12.5}));
  EXPECT_EQ(at(tr, 2.0), (std::vector<double>{1, 20}));
  EXPECT_EQ(at(tr, 3.0), (std::vector<double>{0, 20}));
  EXPECT_EQ(at(tr, 4.0), (std::vector<double>{-1, 20}));
  EXPECT_EQ(at(tr, 100.0), (std::vector<double>{-1, 20}));  // held after the end
  EXPECT_EQ(at(tr, std::nan("")), (std::vector<double>{0, 10}));
}

TEST(Trajectory, InterpolationMatchesTheFormulaEverywhere) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(-3, 3), gap(0.01, 2);
  for (int c = 0; c < testing::property_cases(200); ++c) {
    std::vector<Waypoint> w;
    double t = u(rng);
    for (int i = 0; i < 2 + c % 6; ++i, t += gap(rng)) w.push_back({t, {u(rng), u(rng), u(rng)}});
    const Trajectory tr(w);
    std::uniform_real_distribution<double> tt(w.front().t, w.back().t);
    for (int k = 0; k < 50; ++k) {
      const double s = tt(rng);
      size_t i = 0;
      while (i + 2 < w.size() && w[i + 1].t <= s) ++i;
      const double f = (s - w[i].t) / (w[i + 1].t - w[i].t);
      const auto q = at(tr, s);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(q[j], w[i].q[j] + f * (w[i + 1].q[j] - w[i].q[j]), 1e-12);
    }
  }
}

TEST(Trajectory, LoopsWithItsPeriod) {
  const Trajectory tr({{0.0, {0}}, {1.0, {2}}, {3.0, {0}}}, Trajectory::End::loop);
  EXPECT_NEAR(at(tr, 0.5)[0], 1, 1e-12);
  EXPECT_NEAR(at(tr, 3.5)[0], 1, 1e-12);
  EXPECT_NEAR(at(tr, 6.5)[0], 1, 1e-12);
  EXPECT_NEAR(at(tr, 5.0)[0], 1, 1e-12);
  EXPECT_NEAR(at(tr, -1.0)[0], 0, 1e-12);  // before the start: the first waypoint, as when holding
}

TEST(Trajectory, LookaheadSamplesTheFutureIntoAReusedBuffer) {
  const Trajectory tr({{0.0, {0, 0}}, {1.0, {1, -1}}});
  JointConfigurations out;
  tr.lookahead(0.5, {4, 0.1}, out);
  ASSERT_EQ(out.count(), 4);
  ASSERT_EQ(out.dof(), 2);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(out[k][0], 0.5 + 0.1 * (k + 1), 1e-12);
    EXPECT_NEAR(out[k][1], -(0.5 + 0.1 * (k + 1)), 1e-12);
  }
  const double* data = out[0].data();
  tr.lookahead(0.95, {3, 0.05}, out);  // smaller: same storage
  EXPECT_EQ(out[0].data(), data);
  EXPECT_EQ(out.count(), 3);
  EXPECT_NEAR(out[0][0], 1.0, 1e-12);
  EXPECT_NEAR(out[2][0], 1.0, 1e-12);  // held past the end
}

TEST(Trajectory, ConstructionErrorsNameWaypointAndValue) {
  EXPECT_EQ(testing::error_of([] { Trajectory({}, Trajectory::End::hold, "s.yaml: robot.trajectory"); }),
            "s.yaml: robot.trajectory: needs at least one waypoint");
  EXPECT_EQ(testing::error_of([] { Trajectory({{0, {1, 2}}, {1, {1, 2}}, {1, {0, 0}}}, Trajectory::End::hold, "tr"); }),
            "tr[2].t: 1 is not after the previous waypoint's time 1 (times must increase)");
  EXPECT_EQ(testing::error_of([] { Trajectory({{0, {1, 2}}, {0.5, {1}}}, Trajectory::End::hold, "tr"); }),
            "tr[1].q: expected 2 values like waypoint 0, got 1");
  EXPECT_EQ(testing::error_of([] { Trajectory({{0, {1, 2}}, {0.5, {1, INFINITY}}}, Trajectory::End::hold, "tr"); }),
            "tr[1].q[1]: expected a finite value, got inf");
  EXPECT_EQ(testing::error_of([] { Trajectory({{0, {1}}, {1, {2}}}, Trajectory::End::loop, "tr"); }),
            "tr[1].q[0]: a looping trajectory must end where it starts (1), got 2");
  EXPECT_EQ(testing::error_of([] { Trajectory({{0, {1}}}, Trajectory::End::loop, "tr"); }),
            "tr: a looping trajectory needs at least two waypoints");
}

TEST(Trajectory, ValidationNamesWaypointJointAndValue) {
  const RobotModel m = load_builtin_robot("rx160");
  const Trajectory ok({{0, {0, 0, 0, 0, 0, 0}}, {1, {2.7, -2.3, 2.5, 4.7, 2.0, -4.7}}});
  EXPECT_EQ(testing::error_of([&] { ok.validate(m, "tr"); }), "");
  const Trajectory high({{0, {0, 0, 0, 0, 0, 0}}, {1, {0, 0, 0, 0, 2.5, 0}}});
  EXPECT_EQ(testing::error_of([&] { high.validate(m, "s.yaml: robot.trajectory"); }),
            "s.yaml: robot.trajectory[1].q[4]: joint 'joint_5' = 2.5 is outside its limits [-1.832596, 2.094395]");
  const Trajectory short_q({{0, {0, 0, 0}}});
  EXPECT_EQ(testing::error_of([&] { short_q.validate(m, "tr"); }),
            "tr[0].q: expected 6 joint values for robot 'staubli_rx160', got 3");
}

}  // namespace
}  // namespace cellwatch
