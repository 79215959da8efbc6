#include "robot/dh_model.h"

#include <numbers>
#include <utility>

namespace cellwatch {

namespace {

Pose rot_x(double a) { return {Mat3::from_axis_angle({1, 0, 0}, a), {}}; }
Pose rot_z(double a) { return {Mat3::from_axis_angle({0, 0, 1}, a), {}}; }
Pose trans(double x, double y, double z) { return Pose::translation({x, y, z}); }
double deg(double d) { return d * std::numbers::pi / 180; }
Link make_link(std::string name, std::vector<CollisionShape> shapes = {}) {
  Link l;
  l.name = std::move(name);
  l.shapes = std::move(shapes);
  return l;
}

}  // namespace

RobotModel build_dh_model(const DhTable& table, const std::string& source) {
  std::vector<Link> links;
  std::vector<Joint> joints;
  links.push_back(make_link("link_0", table.base_shapes));
  for (size_t i = 0; i < table.joints.size(); ++i) {
    const DhJoint& row = table.joints[i];
    const bool prismatic = row.type == JointType::prismatic;
    Joint j;
    j.name = row.name.empty() ? "joint_" + std::to_string(i + 1) : row.name;
    j.type = row.type;
    j.parent_link = static_cast<int>(i);
    j.child_link = static_cast<int>(i + 1);
    j.axis = {0, 0, 1};
    // The joint's own offset (theta for revolute, d for prismatic) goes before the motion, the
    // rest of the row after it (classic) or before it (modified); Rz and Tz commute, so d and theta
    // may sit on either side of a motion about z.
    if (table.convention == DhConvention::classic) {
      j.origin = prismatic ? rot_z(row.theta) * trans(0, 0, row.d) : rot_z(row.theta);
      j.child_offset = prismatic ? trans(row.a, 0, 0) * rot_x(row.alpha)
                                 : trans(0, 0, row.d) * trans(row.a, 0, 0) * rot_x(row.alpha);
    } else {
      j.origin = rot_x(row.alpha) * trans(row.a, 0, 0) * rot_z(row.theta) * trans(0, 0, row.d);
      j.child_offset = Pose::identity();
    }
    j.lower = row.lower;
    j.upper = row.upper;
    j.max_velocity = row.max_velocity;
    joints.push_back(std::move(j));
    links.push_back(make_link("link_" + std::to_string(i + 1), row.shapes));
  }
  Joint tool;
  tool.name = "tool_joint";
  tool.type = JointType::fixed;
  tool.parent_link = static_cast<int>(table.joints.size());
  tool.child_link = tool.parent_link + 1;
  tool.origin = table.X_NT;
  joints.push_back(std::move(tool));
  links.push_back(make_link("tool"));
  return RobotModel(table.name, source, std::move(links), std::move(joints), "tool");
}

DhTable rx130_dh_table() {
  constexpr double pi = std::numbers::pi;
  // Boxes: centre in DH frame i, edge lengths along its axes. At q = 0 frame 0 is the base, frame 1
  // sits at the shoulder (x1 = x0, y1 = -z0, z1 = y0), frame 2 at the elbow with x2 along the upper
  // arm (up), frames 3 to 6 up the forearm and wrist (frame 4: y4 = -z0).
  auto box = [](Vec3 centre, Vec3 size) { return CollisionShape{Shape::box(size), Pose::translation(centre), "box"}; };
  auto row = [&](const char* name, double a, double alpha, double d, double theta, double lo_deg, double hi_deg,
                 double speed_deg, CollisionShape shape) {
    DhJoint j;
    j.name = name;
    j.a = a;
    j.alpha = alpha;
    j.d = d;
    j.theta = theta;
    j.lower = deg(lo_deg);
    j.upper = deg(hi_deg);
    j.max_velocity = deg(speed_deg);
    j.shapes.push_back(std::move(shape));
    return j;
  };
  DhTable t;
  t.name = "rx130";
  t.convention = DhConvention::classic;
  t.base_shapes.push_back(box({0, 0, 0.175}, {0.40, 0.40, 0.35}));  // foot, floor to 0.35 m
  t.joints.push_back(row("joint_1", 0, -pi / 2, 0.55, 0, -160, 160, 200, box({0, 0.015, 0}, {0.36, 0.37, 0.40})));
  t.joints.push_back(row("joint_2", 0.625, 0, 0, -pi / 2, -137.5, 137.5, 200, box({-0.31, 0, 0}, {0.88, 0.26, 0.30})));
  t.joints.push_back(row("joint_3", 0, pi / 2, 0, pi / 2, -142.5, 142.5, 255, box({0, 0, 0.085}, {0.24, 0.24, 0.43})));
  t.joints.push_back(row("joint_4", 0, -pi / 2, 0.625, 0, -270, 270, 315, box({0, 0.1275, 0}, {0.18, 0.395, 0.18})));
  t.joints.push_back(row("joint_5", 0, pi / 2, 0, 0, -105, 120, 360, box({0, 0, 0.01}, {0.14, 0.16, 0.16})));
  t.joints.push_back(row("joint_6", 0, 0, 0.11, 0, -270, 270, 870, box({0, 0, -0.01}, {0.10, 0.10, 0.02})));
  t.X_NT = Pose::identity();
  return t;
}

}  // namespace cellwatch
