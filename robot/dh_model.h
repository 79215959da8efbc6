// Robot models from Denavit-Hartenberg tables, and the builtin RX130-like model of the paper.
//
// Conventions (row i describes joint i and the link it moves, link i, whose frame is DH frame i):
// - classic (standard, Craig's "distal"): X_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i); joint i
//   moves about/along z_{i-1}.
// - modified (Craig's "proximal"): X_{i-1,i} = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i); joint i
//   moves about/along z_i. Row i then stores alpha_{i-1} and a_{i-1} in `alpha` and `a`.
// Revolute joints: theta_i = q_i + theta; prismatic joints: d_i = q_i + d.
#pragma once

#include <string>
#include <vector>

#include "kernels/pose.h"
#include "robot/link_geometry.h"
#include "robot/robot_model.h"

namespace cellwatch {

enum class DhConvention { classic, modified };

struct DhJoint {
  std::string name;
  JointType type = JointType::revolute;  // revolute, continuous or prismatic
  double a = 0, alpha = 0, d = 0, theta = 0;  // m, rad; theta (revolute) or d (prismatic) is the offset
  double lower = -Joint::kInf, upper = Joint::kInf, max_velocity = Joint::kInf;
  std::vector<CollisionShape> shapes;  // geometry of link i, in DH frame i
};

struct DhTable {
  std::string name;
  DhConvention convention = DhConvention::classic;
  std::vector<CollisionShape> base_shapes;  // geometry of link 0 (the base), in frame 0
  std::vector<DhJoint> joints;
  Pose X_NT;  // tool frame T in the last DH frame N
};

// Links "link_0" (base) .. "link_N" and "tool" (fixed to link_N at X_NT, the tool link); joints named
// after the rows. Throws ConfigError (prefixed with `source`) like RobotModel.
RobotModel build_dh_model(const DhTable& table, const std::string& source);

// RX130-like arm as in the paper: classic DH with base height 0.55 m, a2 = 0.625 m, d4 = 0.625 m,
// d6 = 0.11 m (approximate public Stäubli RX130 figures, not a calibrated model), arm straight up at
// q = 0 like Stäubli's zero position, joint limits and speeds approximately those of the public RX130
// data sheet, and one box per link sized like the real arm's housings (plausible, not measured).
DhTable rx130_dh_table();

}  // namespace cellwatch
