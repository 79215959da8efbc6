#include "robot/robot_config.h"

#include <utility>

#include "robot/model_library.h"
#include "robot/urdf_model.h"
#include "sensors/config_error.h"
#include "sensors/pose_config.h"

namespace cellwatch {

namespace {

std::shared_ptr<const RobotModel> load_model(const ConfigNode& node) {
  if (node.is_map()) {
    node.check_keys({"urdf", "tool"});
    const ConfigNode urdf = node["urdf"];
    const std::string path = urdf.resolve_path(urdf.as_string());
    const std::string tool = node.get("tool", "");
    try {
      return std::make_shared<const RobotModel>(load_urdf(path, tool));
    } catch (const ConfigError& e) {
      urdf.fail(e.what());
    }
  }
  const std::string spec = node.as_string();
  const std::string prefix = "builtin:";
  if (spec.rfind(prefix, 0) != 0)
    node.fail("expected builtin:<name> or {urdf: path}, got " + node.text());
  try {
    return std::make_shared<const RobotModel>(load_builtin_robot(spec.substr(prefix.size())));
  } catch (const ConfigError& e) {
    node.fail(e.what());
  }
}

Pose load_base(const ConfigNode& node) { return node.exists() ? read_pose(node) : Pose::identity(); }

Trajectory load_trajectory(const ConfigNode& node, bool loop) {
  if (!node.is_sequence() || node.size() == 0)
    node.fail(node.exists() ? "expected a list of waypoints {t, q}, got " + node.text()
                            : "missing (expected a list of waypoints {t, q})");
  std::vector<Waypoint> waypoints;
  for (size_t i = 0; i < node.size(); ++i) {
    const ConfigNode w = node[i];
    w.check_keys({"t", "q"});
    waypoints.push_back({w["t"].as_double(), w["q"].as_doubles()});
  }
  return Trajectory(std::move(waypoints), loop ? Trajectory::End::loop : Trajectory::End::hold,
                    node.file() + ": " + node.path());
}

Lookahead load_lookahead(const ConfigNode& node) {
  Lookahead la;
  if (!node.exists()) return la;
  node.check_keys({"count", "dt"});
  if (node.has("count")) {
    la.count = node["count"].as_int();
    if (la.count < 1) node["count"].fail("expected a positive integer, got " + node["count"].text());
  }
  if (node.has("dt")) la.dt = node["dt"].as_positive();
  return la;
}

}  // namespace

RobotConfig load_robot_config(const ConfigNode& robot) {
  if (!robot.is_map()) robot.fail(robot.exists() ? "expected a map, got " + robot.text() : "missing");
  robot.check_keys({"model", "base", "trajectory", "loop", "lookahead", "safety_margin"});
  auto model = load_model(robot["model"]);
  const Pose X_WB = load_base(robot["base"]);
  const bool loop = robot.get("loop", false);
  Trajectory trajectory = load_trajectory(robot["trajectory"], loop);
  trajectory.validate(*model, robot.file() + ": " + robot["trajectory"].path());
  const Lookahead lookahead = load_lookahead(robot["lookahead"]);
  const double margin = robot.has("safety_margin") ? robot["safety_margin"].as_non_negative() : 0.05;
  return RobotConfig{std::move(model), X_WB, std::move(trajectory), lookahead, margin};
}

}  // namespace cellwatch
