#include "robot/robot_model.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "sensors/config_error.h"

namespace cellwatch {

const char* to_string(JointType type) {
  switch (type) {
    case JointType::revolute: return "revolute";
    case JointType::continuous: return "continuous";
    case JointType::prismatic: return "prismatic";
    case JointType::fixed: return "fixed";
  }
  return "?";
}

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles for Eigen maps");
static_assert(sizeof(Mat3) == 9 * sizeof(double), "Mat3 must be nine packed doubles for Eigen maps");

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
Eigen::Map<RowMat3> rot(Pose& X) { return Eigen::Map<RowMat3>(&X.R.m[0][0]); }
Eigen::Map<const RowMat3> rot(const Pose& X) { return Eigen::Map<const RowMat3>(&X.R.m[0][0]); }
Eigen::Map<Eigen::Vector3d> vec(Vec3& v) { return Eigen::Map<Eigen::Vector3d>(&v.x); }
Eigen::Map<const Eigen::Vector3d> vec(const Vec3& v) { return Eigen::Map<const Eigen::Vector3d>(&v.x); }

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw ConfigError(source + ": " + what);
}

}  // namespace

RobotModel::RobotModel(std::string name, std::string source, std::vector<Link> links, std::vector<Joint> joints,
                       const std::string& tool_link)
    : name_(std::move(name)), source_(std::move(source)) {
  if (links.empty()) fail(source_, "robot '" + name_ + "' has no links");
  // Resolve names and check that links and joints form a tree.
  std::map<std::string, int> link_by_name;
  for (int i = 0; i < static_cast<int>(links.size()); ++i) {
    if (!link_by_name.emplace(links[i].name, i).second) fail(source_, "link '" + links[i].name + "' defined twice");
  }
  std::map<std::string, int> joint_names;
  std::vector<int> parent_joint(links.size(), -1);
  std::vector<std::vector<int>> children(links.size());
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    const Joint& jt = joints[j];
    if (!joint_names.emplace(jt.name, j).second) fail(source_, "joint '" + jt.name + "' defined twice");
    const int n = static_cast<int>(links.size());
    if (jt.parent_link < 0 || jt.parent_link >= n || jt.child_link < 0 || jt.child_link >= n)
      fail(source_, "joint '" + jt.name + "' connects unknown links");
    if (parent_joint[jt.child_link] >= 0)
      fail(source_, "link '" + links[jt.child_link].name + "' is the child of two joints ('" +
                        joints[parent_joint[jt.child_link]].name + "' and '" + jt.name + "')");
    parent_joint[jt.child_link] = j;
    children[jt.parent_link].push_back(j);
    if (jt.movable()) {
      if (!(norm(jt.axis) > 1e-9) || !is_finite(jt.axis))
        fail(source_, "joint '" + jt.name + "' has a zero or invalid axis");
      if (!(jt.lower <= jt.upper))
        fail(source_, "joint '" + jt.name + "' has lower limit " + std::to_string(jt.lower) + " above upper limit " +
                          std::to_string(jt.upper));
    }
  }
  int root = -1;
  for (int i = 0; i < static_cast<int>(links.size()); ++i) {
    if (parent_joint[i] >= 0) continue;
    if (root >= 0) fail(source_, "robot has several root links ('" + links[root].name + "' and '" + links[i].name + "')");
    root = i;
  }
  if (root < 0) fail(source_, "robot has no root link (the joints form a cycle)");

  // Depth-first order from the root; siblings in the order given.
  std::vector<int> order;  // old link index per new index
  std::vector<int> stack{root};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    order.push_back(l);
    for (auto it = children[l].rbegin(); it != children[l].rend(); ++it) stack.push_back(joints[*it].child_link);
  }
  if (order.size() != links.size()) fail(source_, "robot's links are not all connected to the root link");
  std::vector<int> new_index(links.size());
  for (int i = 0; i < static_cast<int>(order.size()); ++i) new_index[order[i]] = i;

  links_.reserve(links.size());
  joints_.reserve(joints.size());
  for (int i = 0; i < static_cast<int>(order.size()); ++i) {
    links_.push_back(std::move(links[order[i]]));
    if (i == 0) {
      links_.back().parent_joint = -1;
      continue;
    }
    Joint jt = std::move(joints[parent_joint[order[i]]]);
    jt.parent_link = new_index[jt.parent_link];
    jt.child_link = i;
    jt.axis = normalized(jt.axis);
    jt.q_index = jt.movable() ? static_cast<int>(movable_.size()) : -1;
    if (jt.movable()) movable_.push_back(i - 1);
    links_.back().parent_joint = i - 1;
    joints_.push_back(std::move(jt));
  }

  for (int i = 0; i < link_count(); ++i) {
    Link& l = links_[i];
    const HullStatus status = link_hull(l.shapes, l.hull);
    if (status == HullStatus::invalid_input || status == HullStatus::failed)
      fail(source_, "link '" + l.name + "': convex hull of its collision geometry failed (" + to_string(status) + ")");
    l.hull_radius = 0;
    for (const Vec3& v : l.hull.vertices()) l.hull_radius = std::max(l.hull_radius, norm(v));
    if (l.has_geometry()) geometry_links_.push_back(i);
  }

  if (!tool_link.empty()) {
    tool_link_ = link_index(tool_link);
    if (tool_link_ < 0) fail(source_, "tool link '" + tool_link + "' not found");
  } else {
    tool_link_ = link_index("tool0");
    if (tool_link_ < 0) tool_link_ = link_count() - 1;
  }
}

int RobotModel::link_index(const std::string& name) const {
  for (int i = 0; i < link_count(); ++i)
    if (links_[i].name == name) return i;
  return -1;
}

void RobotModel::link_poses(std::span<const double> q, const Pose& X_WB, std::span<Pose> X_WL) const {
  assert(static_cast<int>(q.size()) >= dof() && static_cast<int>(X_WL.size()) >= link_count());
  X_WL[0] = X_WB;
  for (int k = 0; k < joint_count(); ++k) {
    const Joint& j = joints_[k];
    const Pose& X_WP = X_WL[j.parent_link];
    Pose& X_WC = X_WL[j.child_link];
    // X_WC = X_WP * origin * motion(q) * child_offset, as rotation R and translation t.
    Eigen::Matrix3d R_WJ = rot(X_WP) * rot(j.origin);
    Eigen::Vector3d t_WJ = rot(X_WP) * vec(j.origin.t) + vec(X_WP.t);
    const Eigen::Vector3d a = vec(j.axis);
    switch (j.type) {
      case JointType::revolute:
      case JointType::continuous: R_WJ = R_WJ * Eigen::AngleAxisd(q[j.q_index], a).toRotationMatrix(); break;
      case JointType::prismatic: t_WJ += R_WJ * (a * q[j.q_index]); break;
      case JointType::fixed: break;
    }
    rot(X_WC) = R_WJ * rot(j.child_offset);
    vec(X_WC.t) = R_WJ * vec(j.child_offset.t) + t_WJ;
  }
}

Pose RobotModel::tool_pose(std::span<const double> q, const Pose& X_WB) const {
  return link_poses(q, X_WB)[tool_link_];
}

std::vector<Pose> RobotModel::link_poses(std::span<const double> q, const Pose& X_WB) const {
  std::vector<Pose> X_WL(link_count());
  link_poses(q, X_WB, X_WL);
  return X_WL;
}

int RobotModel::first_limit_violation(std::span<const double> q, double tolerance) const {
  for (int i = 0; i < dof(); ++i) {
    const Joint& j = movable_joint(i);
    if (!(q[i] >= j.lower - tolerance && q[i] <= j.upper + tolerance)) return i;
  }
  return -1;
}

}  // namespace cellwatch
