// `cellwatch robot MODEL --q ...`: every link's pose and the tool pose as JSON, for checking a model
// by hand (against a CAD model, the robot's pendant or another tool's forward kinematics).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "robot/model_library.h"
#include "robot/robot_model.h"
#include "sensors/config_error.h"
#include "tools/command_line.h"

namespace cellwatch::tools {

namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }  // JSON has no infinity
json vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

json pose_json(const Pose& X) {
  json m = json::array();
  for (int r = 0; r < 3; ++r) m.push_back({X.R.m[r][0], X.R.m[r][1], X.R.m[r][2], X.t[r]});
  m.push_back({0, 0, 0, 1});
  return {{"position", vec(X.t)}, {"rpy", vec(X.R.to_rpy())}, {"matrix", m}};
}

json robot_json(const RobotModel& model, const std::vector<double>& q, const Pose& X_WB) {
  const std::vector<Pose> X_WL = model.link_poses(q, X_WB);
  json joints = json::array();
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& j = model.movable_joint(i);
    joints.push_back({{"name", j.name}, {"type", to_string(j.type)}, {"q", q[i]}, {"lower", number(j.lower)},
                      {"upper", number(j.upper)}, {"max_velocity", number(j.max_velocity)}});
  }
  json links = json::array();
  for (int l = 0; l < model.link_count(); ++l) {
    const Link& link = model.link(l);
    json entry = pose_json(X_WL[l]);
    entry["name"] = link.name;
    entry["parent_joint"] = link.parent_joint >= 0 ? json(model.joint(link.parent_joint).name) : json(nullptr);
    if (link.has_geometry())
      entry["hull"] = {{"vertices", link.hull.vertices().size()}, {"faces", link.hull.face_count()},
                       {"volume", link.hull.volume()}};
    links.push_back(std::move(entry));
  }
  json tool = pose_json(model.tool_pose(X_WL));
  tool["link"] = model.link(model.tool_link()).name;
  return {{"model", model.name()}, {"source", model.source()}, {"dof", model.dof()}, {"base", pose_json(X_WB)},
          {"joints", joints},      {"links", links},            {"tool", tool}};
}

}  // namespace

void add_robot_command(CommandLine& app) {
  struct Options {
    std::string model;
    std::vector<double> q;
    std::vector<double> base;
  };
  auto opts = std::make_shared<Options>();
  Command cmd = app.add_command("robot", "Print a robot model's link and tool poses for a configuration as JSON");
  cmd.add_option("model", opts->model, "builtin:rx130|rx160|ur5e|ur10e, or a URDF file").required();
  cmd.add_option("--q", opts->q, "joint values in the model's joint order, rad or m (default: all 0); "
                                  "write --q=-0.5,1 when the first value is negative")
      .delimiter(',');
  cmd.add_option("--base", opts->base, "base pose x,y,z,roll,pitch,yaw (m, rad; default: identity)")
      .delimiter(',')
      .expected(6);
  cmd.callback([opts] {
    const RobotModel model = load_robot_model(opts->model);
    std::vector<double> q = opts->q;
    if (q.empty()) q.assign(model.dof(), 0.0);
    if (static_cast<int>(q.size()) != model.dof())
      throw ConfigError("--q: expected " + std::to_string(model.dof()) + " values for robot '" + model.name() +
                        "', got " + std::to_string(q.size()));
    if (const int j = model.first_limit_violation(q); j >= 0) {
      const Joint& joint = model.movable_joint(j);
      throw ConfigError("--q: joint '" + joint.name + "' = " + std::to_string(q[j]) + " is outside its limits [" +
                        std::to_string(joint.lower) + ", " + std::to_string(joint.upper) + "]");
    }
    Pose X_WB;
    if (!opts->base.empty()) {
      const auto& b = opts->base;
      X_WB = Pose::from_rpy({b[0], b[1], b[2]}, {b[3], b[4], b[5]});
    }
    std::printf("%s\n", robot_json(model, q, X_WB).dump(2).c_str());
  });
}

}  // namespace cellwatch::tools
