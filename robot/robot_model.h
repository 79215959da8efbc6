// Kinematic model of a robot: a tree of links connected by joints, with collision geometry and a
// convex hull per link, and forward kinematics. Built from DH tables (robot/dh_model.h) or URDF
// (robot/urdf_model.h); model_library.h resolves "builtin:<name>" and URDF paths.
//
// Frames: W world, B the robot's base (= the root link's frame, placed in W by X_WB), L a link.
// A joint maps its parent link's frame P to its child link's frame C:
//   X_PC(q) = origin * motion(q) * child_offset
// where motion(q) rotates by q about `axis` (revolute, continuous) or translates by q along it
// (prismatic). URDF joints have child_offset = identity; classic DH joints keep their trailing
// Tz(d) Tx(a) Rx(alpha) there so that link i's frame is DH frame i.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "kernels/convex_polytope.h"
#include "kernels/pose.h"
#include "kernels/vec3.h"
#include "robot/link_geometry.h"

namespace cellwatch {

enum class JointType { revolute, continuous, prismatic, fixed };
const char* to_string(JointType type);

struct Joint {
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  std::string name;
  JointType type = JointType::fixed;
  int parent_link = -1;
  int child_link = -1;
  Pose origin;        // joint frame J in the parent link frame (URDF <origin>)
  Vec3 axis{0, 0, 1};  // unit, in J
  Pose child_offset;  // child link frame in J after the motion (identity for URDF)
  double lower = -kInf, upper = kInf;  // rad or m; infinite for continuous joints
  double max_velocity = kInf;           // rad/s or m/s (URDF <limit velocity>); informational
  int q_index = -1;   // position of this joint's value in q; -1 for fixed joints

  bool movable() const { return type != JointType::fixed; }
};

struct Link {
  std::string name;
  int parent_joint = -1;  // -1 for the root link
  std::vector<CollisionShape> shapes;  // collision geometry in the link frame
  ConvexPolytope hull;     // convex hull of the shapes in the link frame; empty without shapes
  double hull_radius = 0;  // largest distance of a hull vertex from the link frame's origin

  bool has_geometry() const { return !hull.empty(); }
};

class RobotModel {
 public:
  // Takes links and joints in any order and arranges them depth-first from the root (siblings in the
  // order given), so that every joint's parent link precedes its child: link 0 is the root and
  // joint k's child is link k + 1. The movable joints in that order define the order of q. The link
  // named `tool_link` is the tool (default: "tool0" if present, else the last link in depth-first
  // order). Computes each link's hull. Throws ConfigError, prefixed with `source`, when the links
  // and joints are not a tree (no or several roots, a link with two parents, a cycle, unknown link
  // names), when names repeat, an axis is zero, limits are inverted, or a hull fails.
  RobotModel(std::string name, std::string source, std::vector<Link> links, std::vector<Joint> joints,
             const std::string& tool_link = "");

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }  // builtin name or URDF file

  int link_count() const { return static_cast<int>(links_.size()); }
  int joint_count() const { return static_cast<int>(joints_.size()); }
  int dof() const { return static_cast<int>(movable_.size()); }
  std::span<const Link> links() const { return links_; }
  std::span<const Joint> joints() const { return joints_; }
  const Link& link(int i) const { return links_[i]; }
  const Joint& joint(int i) const { return joints_[i]; }
  // The joint whose value is q[i].
  const Joint& movable_joint(int i) const { return joints_[movable_[i]]; }
  int link_index(const std::string& name) const;  // -1 when absent
  int tool_link() const { return tool_link_; }
  // Links with geometry, in link order (the links that become safety zones and scene parts).
  std::span<const int> geometry_links() const { return geometry_links_; }

  // Poses of every link in W for joint values q (size dof()) with the root link at X_WB. X_WL must
  // hold link_count() poses. Allocation-free; q outside the limits is not checked here.
  void link_poses(std::span<const double> q, const Pose& X_WB, std::span<Pose> X_WL) const;
  // The tool pose out of link poses computed by link_poses.
  Pose tool_pose(std::span<const Pose> X_WL) const { return X_WL[tool_link_]; }
  // Convenience (allocates): the tool pose for q.
  Pose tool_pose(std::span<const double> q, const Pose& X_WB = Pose::identity()) const;
  // Convenience (allocates): every link pose for q.
  std::vector<Pose> link_poses(std::span<const double> q, const Pose& X_WB = Pose::identity()) const;

  // Index of the first joint value outside its limits (with `tolerance`), -1 when all are inside.
  int first_limit_violation(std::span<const double> q, double tolerance = 1e-9) const;

 private:
  std::string name_, source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> movable_;  // joint index per q index
  std::vector<int> geometry_links_;
  int tool_link_ = 0;
};

}  // namespace cellwatch
