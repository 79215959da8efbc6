// What `cellwatch record` writes beside its frame set and `cellwatch replay` reads back: the
// names of the recording's files and of the robot's joints in them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "robot/robot_model.h"

namespace cellwatch::tools {

// DIR/joint_states.csv (sensors/joint_log.h).
inline std::string joint_log_path(const std::string& dir) { return (std::filesystem::path(dir) / "joint_states.csv").string(); }

// The model's movable joints by name, in its q order: the joint log's columns.
inline std::vector<std::string> robot_joint_names(const RobotModel& model) {
  std::vector<std::string> names;
  for (int i = 0; i < model.dof(); ++i) names.push_back(model.movable_joint(i).name);
  return names;
}

}  // namespace cellwatch::tools
