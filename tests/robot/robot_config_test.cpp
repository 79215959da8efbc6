// The scenario's robot section: values read, and every error naming file, key and value.
#include "robot/robot_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "tests/robot/robot_test_util.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

namespace fs = std::filesystem;

RobotConfig load(const std::string& yaml, const std::string& origin = "s.yaml") {
  return load_robot_config(ConfigNode::parse(yaml, origin)["robot"]);
}
std::string error(const std::string& yaml, const std::string& origin = "s.yaml") {
  return testing::error_of([&] { load(yaml, origin); });
}

const char* kQ0 = "[0, 0, 0, 0, 0, 0]";

TEST(RobotConfig, ReadsEveryKey) {
  const RobotConfig c = load(R"(
robot:
  model: builtin:rx130
  base: {position: [1, 2, 0.5], rpy: [0, 0, 1.5707963267948966]}
  trajectory: [{t: 0.0, q: [0, 0, 0, 0, 0, 0]}, {t: 2.0, q: [1, 0.5, 0, 0, 0, 0]}]
  lookahead: {count: 4, dt: 0.1}
  safety_margin: 0.08
)");
  EXPECT_EQ(c.model->name(), "rx130");
  EXPECT_POSE_NEAR(c.X_WB, Pose::from_rpy({1, 2, 0.5}, {0, 0, std::numbers::pi / 2}), 1e-15);
  EXPECT_EQ(c.trajectory.waypoints().size(), 2u);
  EXPECT_EQ(c.trajectory.end(), Trajectory::End::hold);
  EXPECT_EQ(c.lookahead.count, 4);
  EXPECT_EQ(c.lookahead.dt, 0.1);
  EXPECT_EQ(c.safety_margin, 0.08);
}

TEST(RobotConfig, DefaultsAndLoop) {
  const RobotConfig c = load(std::string("robot: {model: builtin:ur5e, loop: true, trajectory: [{t: 0, q: ") + kQ0 +
                             "}, {t: 1, q: [1, 0, 0, 0, 0, 0]}, {t: 2, q: " + kQ0 + "}]}");
  EXPECT_EQ(c.model->name(), "ur5e");
  EXPECT_POSE_NEAR(c.X_WB, Pose::identity(), 0);
  EXPECT_EQ(c.trajectory.end(), Trajectory::End::loop);
  EXPECT_EQ(c.lookahead.count, 10);
  EXPECT_EQ(c.lookahead.dt, 0.05);
  EXPECT_EQ(c.safety_margin, 0.05);
}

TEST(RobotConfig, UrdfPathIsRelativeToTheScenario) {
  const fs::path dir = fs::temp_directory_path() / "cellwatch_robot_config_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "cell");
  fs::copy(testing::source_path("data/robots/ur10e"), dir / "ur10e", fs::copy_options::recursive);
  const std::string scenario = (dir / "cell" / "scene.yaml").string();
  std::ofstream(scenario) << "robot:\n  model: {urdf: ../ur10e/ur10e.urdf, tool: wrist_3_link}\n  trajectory: [{t: 0, q: "
                          << kQ0 << "}]\n";
  const RobotConfig c = load_robot_config(ConfigNode::load_file(scenario)["robot"]);
  EXPECT_EQ(c.model->name(), "ur10e");
  EXPECT_EQ(c.model->link(c.model->tool_link()).name, "wrist_3_link");

  fs::remove(dir / "ur10e" / "meshes" / "collision" / "forearm.stl");
  EXPECT_EQ(testing::error_of([&] { load_robot_config(ConfigNode::load_file(scenario)["robot"]); }),
            scenario + ": robot.model.urdf: " + (dir / "ur10e" / "ur10e.urdf").string() +
                ": link 'forearm_link': mesh 'meshes/collision/forearm.stl': " +
                (dir / "ur10e" / "meshes" / "collision" / "forearm.stl").string() + ": mesh file not found");
}

TEST(RobotConfig, EveryErrorNamesKeyAndValue) {
  const std::string traj = std::string("trajectory: [{t: 0, q: ") + kQ0 + "}]";
  EXPECT_EQ(error("cell: {}"), "s.yaml: robot: missing");
  EXPECT_EQ(error("robot: {model: builtin:kuka, " + traj + "}"),
            "s.yaml: robot.model: unknown builtin robot 'kuka' (builtin robots: rx130, rx160, ur5e, ur10e)");
  EXPECT_EQ(error("robot: {model: rx130, " + traj + "}"),
            "s.yaml: robot.model: expected builtin:<name> or {urdf: path}, got rx130");
  EXPECT_EQ(error("robot: {" + traj + "}"), "s.yaml: robot.model: missing (expected a string)");
  EXPECT_EQ(error("robot: {model: {urdf: nowhere.urdf}, " + traj + "}", "/tmp/s.yaml"),
            "/tmp/s.yaml: robot.model.urdf: /tmp/nowhere.urdf: cannot open URDF file");
  EXPECT_EQ(error("robot: {model: {file: x.urdf}, " + traj + "}"),
            "s.yaml: robot.model.file: unknown key 'file' (allowed here: urdf, tool)");
  EXPECT_EQ(error("robot: {model: builtin:rx130, speed: 3, " + traj + "}"),
            "s.yaml: robot.speed: unknown key 'speed' (allowed here: model, base, trajectory, loop, lookahead, "
            "safety_margin)");
  EXPECT_EQ(error("robot: {model: builtin:rx130}"), "s.yaml: robot.trajectory: missing (expected a list of waypoints {t, q})");
  EXPECT_EQ(error("robot: {model: builtin:rx130, trajectory: []}"),
            "s.yaml: robot.trajectory: expected a list of waypoints {t, q}, got []");
  EXPECT_EQ(error("robot: {model: builtin:rx130, trajectory: [{t: 0, q: [0, 0, 0]}]}"),
            "s.yaml: robot.trajectory[0].q: expected 6 joint values for robot 'rx130', got 3");
  EXPECT_EQ(error("robot: {model: builtin:rx130, trajectory: [{t: 0, q: [0, 0, 0, 0, 0, 0]}, {t: 1, q: [0, 3, 0, 0, 0, 0]}]}"),
            "s.yaml: robot.trajectory[1].q[1]: joint 'joint_2' = 3 is outside its limits [-2.399827721, 2.399827721]");
  EXPECT_EQ(error("robot: {model: builtin:rx130, trajectory: [{t: 1, q: " + std::string(kQ0) + "}, {t: 0.5, q: " + kQ0 + "}]}"),
            "s.yaml: robot.trajectory[1].t: 0.5 is not after the previous waypoint's time 1 (times must increase)");
  EXPECT_EQ(error("robot: {model: builtin:rx130, trajectory: [{t: 0, q: [0, 0, 0, 0, 0, 0], v: 1}]}"),
            "s.yaml: robot.trajectory[0].v: unknown key 'v' (allowed here: t, q)");
  EXPECT_EQ(error("robot: {model: builtin:rx130, trajectory: [{q: [0, 0, 0, 0, 0, 0]}]}"),
            "s.yaml: robot.trajectory[0].t: missing (expected a number)");
  EXPECT_EQ(error("robot: {model: builtin:rx130, trajectory: [{t: 0, q: [0, a, 0, 0, 0, 0]}]}"),
            "s.yaml: robot.trajectory[0].q: expected a list of numbers, got [0, a, 0, 0, 0, 0]");
  EXPECT_EQ(error("robot: {model: builtin:rx130, base: {position: [1, 2]}, " + traj + "}"),
            "s.yaml: robot.base.position: expected 3 numbers, got [1, 2]");
  EXPECT_EQ(error("robot: {model: builtin:rx130, base: {pos: [1, 2, 3]}, " + traj + "}"),
            "s.yaml: robot.base.pos: unknown key 'pos' (allowed here: position, look_at, up, rpy, matrix)");
  EXPECT_EQ(error("robot: {model: builtin:rx130, lookahead: {count: 0}, " + traj + "}"),
            "s.yaml: robot.lookahead.count: expected a positive integer, got 0");
  EXPECT_EQ(error("robot: {model: builtin:rx130, lookahead: {count: 3, dt: -1}, " + traj + "}"),
            "s.yaml: robot.lookahead.dt: expected a positive number, got -1");
  EXPECT_EQ(error("robot: {model: builtin:rx130, safety_margin: -0.01, " + traj + "}"),
            "s.yaml: robot.safety_margin: expected a non-negative number, got -0.01");
  EXPECT_EQ(error("robot: {model: builtin:rx130, loop: maybe, " + traj + "}"),
            "s.yaml: robot.loop: expected true or false, got maybe");
  EXPECT_EQ(error("robot: {model: builtin:rx130, loop: true, trajectory: [{t: 0, q: " + std::string(kQ0) +
                  "}, {t: 1, q: [0, 1, 0, 0, 0, 0]}]}"),
            "s.yaml: robot.trajectory[1].q[1]: a looping trajectory must end where it starts (0), got 1");
}

}  // namespace
}  // namespace cellwatch
