// Forward kinematics against poses computed by hand, and DH models against URDF models of the same arm.
#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "robot/dh_model.h"
#include "robot/model_library.h"
#include "robot/robot_model.h"
#include "tests/robot/robot_test_util.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using std::numbers::pi;

Pose at(double x, double y, double z, Mat3 R = Mat3::identity()) { return {R, {x, y, z}}; }
Mat3 rx(double a) { return Mat3::from_axis_angle({1, 0, 0}, a); }
Mat3 ry(double a) { return Mat3::from_axis_angle({0, 1, 0}, a); }
Mat3 rz(double a) { return Mat3::from_axis_angle({0, 0, 1}, a); }

using testing::rx160;
const RobotModel& ur5e() {
  static const RobotModel m = load_builtin_robot("ur5e");
  return m;
}
const RobotModel& ur10e() {
  static const RobotModel m = load_builtin_robot("ur10e");
  return m;
}

TEST(Kinematics, Rx160StructureAndJointOrder) {
  const RobotModel& m = rx160();
  EXPECT_EQ(m.name(), "staubli_rx160");
  ASSERT_EQ(m.dof(), 6);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m.movable_joint(i).name, "joint_" + std::to_string(i + 1));
  EXPECT_EQ(m.link(0).name, "base_link");
  EXPECT_EQ(m.link(m.tool_link()).name, "tool0");
  EXPECT_EQ(m.geometry_links().size(), 7u);  // base_link, link_1 .. link_6
  EXPECT_NEAR(m.movable_joint(0).upper, 2.792527, 1e-12);
  EXPECT_NEAR(m.movable_joint(4).lower, -1.832596, 1e-12);
  EXPECT_NEAR(m.movable_joint(5).max_velocity, 15.184364, 1e-12);
  // Joint k's child is link k + 1, and parents come first.
  for (int k = 0; k < m.joint_count(); ++k) {
    EXPECT_EQ(m.joint(k).child_link, k + 1);
    EXPECT_LT(m.joint(k).parent_link, k + 1);
  }
}

TEST(Kinematics, Rx160ToolPosesByHand) {
  const RobotModel& m = rx160();
  // q = 0: the arm stands straight up. z: 0.55 (J1) + 0.825 (J3) + 0.625 (J5) + 0.11 (J6) = 2.11,
  // x: the 0.15 shoulder offset of J2. flange (0,-pi/2,0) then tool0 (0,pi/2,0): identity rotation.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>(6, 0.0)), at(0.15, 0, 2.11), 1e-6);
  // J1 = pi/2 turns everything about z: the shoulder offset now points along +y.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>{pi / 2, 0, 0, 0, 0, 0}), at(0, 0.15, 2.11, rz(pi / 2)), 1e-6);
  // J2 = pi/2 about +y at (0.15, 0, 0.55): the arm lies along +x, 0.825 + 0.625 + 0.11 = 1.56 long.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>{0, pi / 2, 0, 0, 0, 0}), at(1.71, 0, 0.55, ry(pi / 2)), 1e-6);
  // J3 = -pi/2 about +y at the elbow (0.15, 0, 1.375): the forearm points along -x, 0.735 long.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>{0, 0, -pi / 2, 0, 0, 0}), at(-0.585, 0, 1.375, ry(-pi / 2)),
                   1e-6);
  // J5 = pi/2 about +y at the wrist centre (0.15, 0, 2.0): the 0.11 flange offset points along +x.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>{0, 0, 0, 0, pi / 2, 0}), at(0.26, 0, 2.0, ry(pi / 2)), 1e-6);
  // J4 and J6 spin about the vertical forearm and flange axes: positions unchanged.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>{0, 0, 0, 0.3, 0, -0.4}), at(0.15, 0, 2.11, rz(-0.1)), 1e-6);
}

TEST(Kinematics, Rx160LinkPosesByHand) {
  const RobotModel& m = rx160();
  const auto X = m.link_poses(std::vector<double>{0, pi / 2, 0, 0, 0, 0});
  EXPECT_POSE_NEAR(X[m.link_index("base_link")], at(0, 0, 0), 1e-12);
  EXPECT_POSE_NEAR(X[m.link_index("link_1")], at(0, 0, 0.55), 1e-12);
  EXPECT_POSE_NEAR(X[m.link_index("link_2")], at(0.15, 0, 0.55, ry(pi / 2)), 1e-12);
  EXPECT_POSE_NEAR(X[m.link_index("link_3")], at(0.975, 0, 0.55, ry(pi / 2)), 1e-12);
  EXPECT_POSE_NEAR(X[m.link_index("base")], at(0, 0, 0.55), 1e-12);
}

TEST(Kinematics, BasePoseMovesEveryLink) {
  const RobotModel& m = rx160();
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(-2, 2);
  for (int c = 0; c < testing::property_cases(200); ++c) {
    const auto q = testing::random_q(m, rng);
    const Pose X_WB = Pose::from_rpy({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
    const auto local = m.link_poses(q);
    const auto world = m.link_poses(q, X_WB);
    for (int l = 0; l < m.link_count(); ++l) EXPECT_POSE_NEAR(world[l], X_WB * local[l], 1e-12);
  }
}

// UR e-series, classic DH (UR's published parameters, which config/default_kinematics.yaml encodes as
// joint origins: shoulder z = d1, forearm x = a2, wrist_1 x = a3 and z = d4, wrist_2 y = -d5,
// wrist_3 y = d6). At q = 0 the DH frame 6 sits at (a2 + a3, -(d4 + d6), d1 - d5) with rotation
// Rx(pi/2) in the DH base frame, which is the URDF's `base` link: the world link rotated by pi about z.
struct UrDh {
  double d1, a2, a3, d4, d5, d6;
};
constexpr UrDh kUr5e{0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996};
constexpr UrDh kUr10e{0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655};

Pose ur_base_frame_tool(const RobotModel& m, const std::vector<double>& q) {
  const auto X = m.link_poses(q);
  return X[m.link_index("base")].inverse() * X[m.link_index("tool0")];
}

void check_ur_by_hand(const RobotModel& m, const UrDh& p) {
  // q = 0: the arm lies along -x of the base frame.
  EXPECT_POSE_NEAR(ur_base_frame_tool(m, std::vector<double>(6, 0.0)),
                   at(p.a2 + p.a3, -(p.d4 + p.d6), p.d1 - p.d5, rx(pi / 2)), 1e-9);
  // World frame: base is the world rotated by pi about z.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>(6, 0.0)),
                   at(-(p.a2 + p.a3), p.d4 + p.d6, p.d1 - p.d5, rz(pi) * rx(pi / 2)), 1e-9);
  // Shoulder pan pi/2: everything turns about z, (x, y) -> (-y, x).
  EXPECT_POSE_NEAR(ur_base_frame_tool(m, {pi / 2, 0, 0, 0, 0, 0}),
                   at(p.d4 + p.d6, p.a2 + p.a3, p.d1 - p.d5, rz(pi / 2) * rx(pi / 2)), 1e-9);
  // Shoulder lift -pi/2 turns the chain after the shoulder about +y by pi/2, (x, y, z) -> (z, y, -x)
  // around the shoulder point (0, 0, d1): the arm points straight up.
  EXPECT_POSE_NEAR(ur_base_frame_tool(m, {0, -pi / 2, 0, 0, 0, 0}),
                   at(-p.d5, -(p.d4 + p.d6), p.d1 - (p.a2 + p.a3), ry(pi / 2) * rx(pi / 2)), 1e-9);
  // Wrist 2 = pi/2 turns the last offset d6 (along -y) about the wrist-2 axis (-z at q = 0): it
  // then points along -x... about -z by pi/2 maps -y to -x.
  EXPECT_POSE_NEAR(ur_base_frame_tool(m, {0, 0, 0, 0, pi / 2, 0}),
                   at(p.a2 + p.a3 - p.d6, -p.d4, p.d1 - p.d5, rz(-pi / 2) * rx(pi / 2)), 1e-9);
}

TEST(Kinematics, Ur5eToolPosesByHand) { check_ur_by_hand(ur5e(), kUr5e); }
TEST(Kinematics, Ur10eToolPosesByHand) { check_ur_by_hand(ur10e(), kUr10e); }

DhTable ur_dh_table(const UrDh& p, DhConvention convention) {
  DhTable t;
  t.name = "ur_dh";
  t.convention = convention;
  auto row = [](double a, double alpha, double d) {
    DhJoint j;
    j.a = a;
    j.alpha = alpha;
    j.d = d;
    return j;
  };
  if (convention == DhConvention::classic) {
    t.joints = {row(0, pi / 2, p.d1), row(p.a2, 0, 0), row(p.a3, 0, 0),
                row(0, pi / 2, p.d4), row(0, -pi / 2, p.d5), row(0, 0, p.d6)};
  } else {  // modified: row i holds a_{i-1}, alpha_{i-1} and d_i
    t.joints = {row(0, 0, p.d1), row(0, pi / 2, 0), row(p.a2, 0, 0),
                row(p.a3, 0, p.d4), row(0, pi / 2, p.d5), row(0, -pi / 2, p.d6)};
  }
  return t;
}

// The URDF model, seen from its `base` link, against the DH model; the tool offset between DH frame
// 6 and tool0 is determined at q = 0 and must then hold for every q. It turns out to be the identity.
void check_dh_matches_urdf(const RobotModel& urdf, const UrDh& p) {
  for (const auto convention : {DhConvention::classic, DhConvention::modified}) {
    const RobotModel dh = build_dh_model(ur_dh_table(p, convention), "test");
    ASSERT_EQ(dh.dof(), 6);
    const std::vector<double> zero(6, 0.0);
    const Pose X_6T = dh.tool_pose(zero).inverse() * ur_base_frame_tool(urdf, zero);
    EXPECT_POSE_NEAR(X_6T, Pose::identity(), 1e-9);
    auto rng = testing::test_rng();
    for (int c = 0; c < testing::property_cases(1000); ++c) {
      const auto q = testing::random_q(urdf, rng);
      EXPECT_POSE_NEAR(dh.tool_pose(q) * X_6T, ur_base_frame_tool(urdf, q), 1e-9);
    }
  }
}

TEST(Kinematics, Ur5eDhMatchesUrdf) { check_dh_matches_urdf(ur5e(), kUr5e); }
TEST(Kinematics, Ur10eDhMatchesUrdf) { check_dh_matches_urdf(ur10e(), kUr10e); }

TEST(Kinematics, Rx130BuiltinByHand) {
  const RobotModel m = load_builtin_robot("rx130");
  EXPECT_EQ(m.source(), "builtin:rx130");
  ASSERT_EQ(m.dof(), 6);
  EXPECT_EQ(m.link_count(), 8);  // link_0 .. link_6, tool
  EXPECT_EQ(m.geometry_links().size(), 7u);
  EXPECT_EQ(m.link(m.tool_link()).name, "tool");
  // Straight up at q = 0: 0.55 + 0.625 + 0.625 + 0.11.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>(6, 0.0)), at(0, 0, 1.91), 1e-12);
  // J2 = pi/2 about +y at the shoulder: the arm lies along +x.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>{0, pi / 2, 0, 0, 0, 0}), at(1.36, 0, 0.55, ry(pi / 2)), 1e-12);
  // J3 = pi/2 about +y at the elbow (0, 0, 1.175): the forearm along +x.
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>{0, 0, pi / 2, 0, 0, 0}), at(0.735, 0, 1.175, ry(pi / 2)), 1e-12);
  // J5 = -pi/2 about +y at the wrist centre (0, 0, 1.8).
  EXPECT_POSE_NEAR(m.tool_pose(std::vector<double>{0, 0, 0, 0, -pi / 2, 0}), at(-0.11, 0, 1.8, ry(-pi / 2)), 1e-12);
  // Limits from the (approximate) data sheet: J5 -105 .. +120 degrees.
  EXPECT_NEAR(m.movable_joint(4).lower, -105 * pi / 180, 1e-12);
  EXPECT_NEAR(m.movable_joint(4).upper, 120 * pi / 180, 1e-12);
}

// The RX130 table's structure with the RX160's numbers (shoulder offset a1 = 0.15, upper arm 0.825)
// must reproduce the RX160 URDF: same axes, signs and zero position, link frames at the joints.
TEST(Kinematics, Rx130TableWithRx160NumbersMatchesRx160Urdf) {
  DhTable t = rx130_dh_table();
  t.joints[0].a = 0.15;
  t.joints[1].a = 0.825;
  const RobotModel dh = build_dh_model(t, "test");
  const RobotModel& urdf = rx160();
  auto rng = testing::test_rng();
  for (int c = 0; c < testing::property_cases(1000); ++c) {
    const auto q = testing::random_q(urdf, rng);
    EXPECT_POSE_NEAR(dh.tool_pose(q), urdf.tool_pose(q), 1e-9);
  }
}

TEST(Kinematics, ModifiedAndClassicDhAgreeWithPrismaticJoints) {
  // A SCARA-like arm: revolute, revolute, prismatic (along -z), revolute.
  DhTable classic;
  classic.convention = DhConvention::classic;
  auto row = [](JointType type, double a, double alpha, double d, double theta) {
    DhJoint j;
    j.type = type;
    j.a = a;
    j.alpha = alpha;
    j.d = d;
    j.theta = theta;
    return j;
  };
  classic.joints = {row(JointType::revolute, 0.4, 0, 0.5, 0.1), row(JointType::revolute, 0.3, pi, 0, 0),
                    row(JointType::prismatic, 0, 0, 0.05, 0), row(JointType::revolute, 0, 0, 0.1, 0)};
  DhTable modified = classic;
  modified.convention = DhConvention::modified;
  modified.joints = {row(JointType::revolute, 0, 0, 0.5, 0.1), row(JointType::revolute, 0.4, 0, 0, 0),
                     row(JointType::prismatic, 0.3, pi, 0.05, 0), row(JointType::revolute, 0, 0, 0.1, 0)};
  const RobotModel a = build_dh_model(classic, "classic"), b = build_dh_model(modified, "modified");
  // By hand at q = 0: x = 0.4 cos(0.1) + 0.3 cos(0.1), y likewise with sin; z = 0.5 - 0.05 - 0.1
  // (the second joint's alpha = pi flips z down), rotation Rz(0.1) Rx(pi).
  EXPECT_POSE_NEAR(a.tool_pose(std::vector<double>(4, 0.0)),
                   at(0.7 * std::cos(0.1), 0.7 * std::sin(0.1), 0.35, rz(0.1) * rx(pi)), 1e-12);
  // The prismatic joint moves the tool down along z.
  EXPECT_NEAR(a.tool_pose(std::vector<double>{0, 0, 0.2, 0}).t.z, 0.15, 1e-12);
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(-2, 2);
  for (int c = 0; c < testing::property_cases(500); ++c) {
    const std::vector<double> q{u(rng), u(rng), u(rng), u(rng)};
    EXPECT_POSE_NEAR(a.tool_pose(q), b.tool_pose(q), 1e-12);
  }
}

TEST(Kinematics, LimitViolationsAreFound) {
  const RobotModel& m = rx160();
  EXPECT_EQ(m.first_limit_violation(std::vector<double>(6, 0.0)), -1);
  EXPECT_EQ(m.first_limit_violation(std::vector<double>{0, 0, 2.7, 0, 0, 0}), 2);
  EXPECT_EQ(m.first_limit_violation(std::vector<double>{0, 0, 0, 0, -1.9, 0}), 4);
  EXPECT_EQ(m.first_limit_violation(std::vector<double>{std::nan(""), 0, 0, 0, 0, 0}), 0);
}

}  // namespace
}  // namespace cellwatch

namespace cellwatch {
namespace {

Link named_link(const std::string& name) {
  Link l;
  l.name = name;
  return l;
}
Joint joint(const std::string& name, int parent, int child, JointType type = JointType::revolute) {
  Joint j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  return j;
}

TEST(RobotModel, OrdersATreeDepthFirstWhateverTheInputOrder) {
  // Input: tip(0) <- mid(1) <- root(2), plus a side branch root(2) -> side(3).
  std::vector<Link> links{named_link("tip"), named_link("mid"), named_link("root"), named_link("side")};
  std::vector<Joint> joints{joint("j_tip", 1, 0), joint("j_side", 2, 3, JointType::prismatic), joint("j_mid", 2, 1)};
  const RobotModel m("tree", "test", links, joints);
  ASSERT_EQ(m.link_count(), 4);
  EXPECT_EQ(m.link(0).name, "root");
  // Siblings keep their input order: j_side before j_mid.
  EXPECT_EQ(m.link(1).name, "side");
  EXPECT_EQ(m.link(2).name, "mid");
  EXPECT_EQ(m.link(3).name, "tip");
  ASSERT_EQ(m.dof(), 3);
  EXPECT_EQ(m.movable_joint(0).name, "j_side");
  EXPECT_EQ(m.movable_joint(1).name, "j_mid");
  EXPECT_EQ(m.movable_joint(2).name, "j_tip");
  EXPECT_EQ(m.link(m.tool_link()).name, "tip");
  EXPECT_EQ(m.joint(2).parent_link, 2);
}

TEST(RobotModel, RejectsWhatIsNotATree) {
  auto build = [](std::vector<Link> links, std::vector<Joint> joints) {
    return testing::error_of([&] { RobotModel("r", "r.urdf", links, joints); });
  };
  const std::vector<Link> ab{named_link("a"), named_link("b")};
  const std::vector<Link> abc{named_link("a"), named_link("b"), named_link("c")};
  EXPECT_EQ(build({}, {}), "r.urdf: robot 'r' has no links");
  EXPECT_EQ(build({named_link("a"), named_link("a")}, {joint("j", 0, 1)}), "r.urdf: link 'a' defined twice");
  EXPECT_EQ(build(abc, {joint("j", 0, 1), joint("j", 0, 2)}), "r.urdf: joint 'j' defined twice");
  EXPECT_EQ(build(ab, {joint("j", 0, 5)}), "r.urdf: joint 'j' connects unknown links");
  EXPECT_EQ(build(abc, {joint("j1", 0, 2), joint("j2", 1, 2)}),
            "r.urdf: link 'c' is the child of two joints ('j1' and 'j2')");
  EXPECT_EQ(build(abc, {joint("j1", 0, 1)}), "r.urdf: robot has several root links ('a' and 'c')");
  EXPECT_EQ(build(ab, {joint("j1", 0, 1), joint("j2", 1, 0)}), "r.urdf: robot has no root link (the joints form a cycle)");
  // b and c hold each other in a cycle beside the root a.
  EXPECT_EQ(build(abc, {joint("j1", 1, 2), joint("j2", 2, 1)}),
            "r.urdf: robot's links are not all connected to the root link");
  Joint inverted = joint("j", 0, 1);
  inverted.lower = 1;
  inverted.upper = -1;
  EXPECT_EQ(build(ab, {inverted}), "r.urdf: joint 'j' has lower limit 1.000000 above upper limit -1.000000");
  EXPECT_EQ(testing::error_of([&] { RobotModel("r", "r.urdf", ab, {joint("j", 0, 1)}, "c"); }),
            "r.urdf: tool link 'c' not found");
}

}  // namespace
}  // namespace cellwatch
