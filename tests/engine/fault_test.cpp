// Faults injected by the simulation (the scenario's faults: section) against the engine's checks:
// each fault makes exactly its frames unsafe with its own reason, and the cycle is safe again
// after it (a moved camera stays unsafe). tests/engine/data/faults.yaml, noisy cameras.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "sensors/cell_scenario.h"
#include "sensors/config_error.h"
#include "sensors/config_node.h"
#include "sensors/fault_schedule.h"
#include "tests/engine/scenario_rig.h"
#include "tests/support/errors.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

// Runs frames 0..last and checks every frame's reason: `reason` on [first, until], none elsewhere.
void expect_fault(int first, int until, int last, UnsafeReason reason, const std::string& sensor_name) {
  testing::ScenarioRig rig("tests/engine/data/faults.yaml");
  for (int k = 0; k <= last; ++k) {
    if (k < first - 1 && k >= 5) continue;  // frames between learning and the fault: nothing new
    const CycleReport& r = rig.cycle(k, true);
    if (k >= first && k <= until) {
      EXPECT_FALSE(r.safe) << "frame " << k;
      EXPECT_EQ(to_string(r.reason), std::string(to_string(reason))) << "frame " << k << ": " << r.reason_text;
      if (!sensor_name.empty()) {
        EXPECT_NE(r.reason_text.find("sensor " + sensor_name), std::string::npos) << r.reason_text;
      }
    } else {
      EXPECT_TRUE(r.safe) << "frame " << k << ": " << r.reason_text;
    }
  }
}

TEST(Faults, CoveredCameraIsBlindedWhileCovered) { expect_fault(5, 6, 7, UnsafeReason::camera_blinded, "cam1"); }
TEST(Faults, DroppedFrameIsMissing) { expect_fault(9, 9, 10, UnsafeReason::frame_missing, "cam1"); }
TEST(Faults, DelayedFrameIsStale) { expect_fault(12, 12, 13, UnsafeReason::frame_stale, "cam0"); }
TEST(Faults, NanJointStateIsRejected) { expect_fault(15, 15, 16, UnsafeReason::joint_state, ""); }
TEST(Faults, JointOffsetIsSeenAsRobotMismatch) { expect_fault(18, 18, 19, UnsafeReason::robot_mismatch, ""); }
TEST(Faults, MovedCameraStaysUnsafeUntilRecommissioned) {
  // The camera is back at frame 22; the verdict holds (its reference can no longer be trusted).
  expect_fault(21, 22, 22, UnsafeReason::camera_moved, "cam0");
}

// No camera moves, and the engine's noise margins are 2 sigma: the moved test's per-pixel gain
// (CycleReport::camera_shift) must stay far enough below its detection threshold that 1500 cycles
// of two cameras give no false `camera_moved`. 5.5 standard deviations: a normal tail of 2e-8
// per shift and cycle, 5e-4 for the paper cell's 8 shifts x 2 cameras x 1500 cycles. When the
// reference tolerance followed the 2-sigma noise margin (1 sigma of the raw readings), cam0 stood
// 3.4 deviations below (4.4 over these cycles) and latched at cycle 343; at 3 sigma it stands 7.5.
TEST(Faults, NoFalseMoveWithTwoSigmaNoiseMargins) {
  // The paper cell names no files: its copy runs anywhere.
  const std::string path = testing::scenario_with_engine_lines("scenarios/paper_cell.yaml", "  noise_sigmas: 2\n",
                                                               "paper_cell_s2.yaml");
  ASSERT_FALSE(path.empty());
  testing::ScenarioRig rig(path);
  // The tolerance is 3 sigma of the filtered noise (sigma 1 cm + 5 mm/m, halved by the mean)
  // while the noise margins are 2.
  ASSERT_EQ(rig.sc.engine.integrity_tolerance.size(), 2u);
  EXPECT_FLOAT_EQ(rig.sc.engine.integrity_tolerance[0].margin, 0.015f);
  EXPECT_FLOAT_EQ(rig.sc.engine.integrity_tolerance[0].margin_per_m, 0.0075f);
  EXPECT_FLOAT_EQ(rig.sc.engine.sensor_stages[0].noise_margin, 0.01f);
  const int learn = rig.sc.engine.integrity.learn_frames, frames = testing::property_cases(40);
  const double threshold = rig.sc.engine.integrity.shift_fraction;  // per pixel: the lower of the two
  std::vector<std::vector<double>> gains(rig.sc.engine.sensors.size());
  for (int k = 0; k < learn + frames; ++k) {
    const CycleReport& r = rig.cycle(k, true);
    ASSERT_NE(r.reason, UnsafeReason::camera_moved) << "frame " << k << ": " << r.reason_text;
    for (size_t i = 0; k >= learn && i < gains.size(); ++i) gains[i].push_back(r.camera_shift[i]);
  }
  for (size_t i = 0; i < gains.size(); ++i) {
    const std::vector<double>& g = gains[i];
    double mean = 0, var = 0;
    for (double x : g) mean += x / static_cast<double>(g.size());
    for (double x : g) var += (x - mean) * (x - mean) / static_cast<double>(g.size() - 1);
    const double deviations = (threshold - mean) / std::sqrt(var);
    EXPECT_GT(deviations, 5.5) << rig.sc.engine.sensors[i].name << ": gain per pixel " << mean << " +- " << std::sqrt(var)
                               << ", threshold " << threshold;
  }
}

TEST(Faults, UnknownKeysAndBadValuesAreErrors) {
  const std::vector<Sensor> sensors = load_cell_scenario(testing::source_path("tests/engine/data/faults.yaml")).sensors;
  const auto error = [&](const std::string& yaml) {
    return testing::error_of([&] { FaultSchedule(ConfigNode::parse(yaml, "f.yaml")["faults"], sensors); });
  };
  EXPECT_NE(error("faults: [{sensor: cam0, from: 1, to: 2, dorp: true}]").find("dorp"), std::string::npos);
  EXPECT_NE(error("faults: [{sensor: cam7, from: 1, to: 2, drop: true}]").find("no sensor named 'cam7'"), std::string::npos);
  EXPECT_NE(error("faults: [{sensor: cam0, from: 2, to: 1, drop: true}]").find("faults[0].to"), std::string::npos);
  EXPECT_NE(error("faults: [{sensor: cam0, at: 1, drop: true, cover: true}]").find("exactly one effect"), std::string::npos);
  EXPECT_NE(error("faults: [{joints: true, from: 1, to: 2, drop: true}]").find("not a joint fault"), std::string::npos);
  EXPECT_NE(error("faults: [{sensor: cam0, at: 1, move: {position: [0, 0, 0], yaw: 1}}]").find("yaw"), std::string::npos);
  const FaultSchedule f(ConfigNode::parse("faults: [{joints: true, from: 1, to: 2, value: nan}]", "f.yaml")["faults"], sensors);
  std::vector<double> q{0.1, 0.2};
  f.corrupt_joints(1.5, q);
  EXPECT_TRUE(std::isnan(q[0]) && std::isnan(q[1]));
}

}  // namespace
}  // namespace cellwatch
