// The `robot` section of a scenario file (DESIGN.md):
//   robot:
//     model: builtin:rx130            # builtin:rx130|rx160|ur5e|ur10e, or {urdf: path, tool: link}
//     base: {position: [x,y,z], rpy: [r,p,y]}  # optional, default: at the origin; any form of
//                                               # sensors/pose_config.h (rpy, matrix, look_at)
//     trajectory: [{t: 0.0, q: [...]}, {t: 2.0, q: [...]}]  # radians/metres, linear in time
//     loop: false                      # optional: repeat the trajectory instead of holding its end
//     lookahead: {count: 10, dt: 0.05} # optional, these defaults
//     safety_margin: 0.05              # optional, metres, default 0.05
// The URDF path is relative to the scenario file.
#pragma once

#include <memory>

#include "kernels/pose.h"
#include "robot/robot_model.h"
#include "robot/trajectory.h"
#include "sensors/config_node.h"

namespace cellwatch {

struct RobotConfig {
  std::shared_ptr<const RobotModel> model;
  Pose X_WB;  // base (root link) in the world
  Trajectory trajectory;
  Lookahead lookahead;
  double safety_margin = 0.05;
};

// Throws ConfigError "file: robot.<key>: ..." naming the key and the bad value: unknown keys or
// model, missing URDF or mesh file, wrong number of joint values, values outside joint limits,
// times that do not increase, non-positive lookahead, negative margin.
RobotConfig load_robot_config(const ConfigNode& robot);

}  // namespace cellwatch
