// URDF loading: joint types, primitives, meshes (STL, DAE, scale, package:// names) and errors.
#include "robot/urdf_model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "sensors/mesh_file.h"
#include "robot/model_library.h"
#include "sensors/config_error.h"
#include "tests/robot/robot_test_util.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

namespace fs = std::filesystem;
using std::numbers::pi;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cellwatch_robot_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string robot(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "\n</robot>\n"; }

const char* kPrimitives = R"(
  <link name="base"><collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.4 0.2"/></geometry></collision></link>
  <link name="slider"><collision><geometry><cylinder radius="0.05" length="0.5"/></geometry></collision>
                      <collision><origin xyz="0 0 0.3"/><geometry><sphere radius="0.08"/></geometry></collision></link>
  <link name="wheel"/>
  <link name="tip"/>
  <joint name="lift" type="prismatic"><parent link="base"/><child link="slider"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.4" effort="1" velocity="0.5"/></joint>
  <joint name="spin" type="continuous"><parent link="slider"/><child link="wheel"/><origin xyz="0.1 0 0.3" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="wheel"/><child link="tip"/><origin xyz="0 0.2 0"/></joint>
)";

TEST(Urdf, PrimitivesPrismaticAndContinuousJoints) {
  const RobotModel m = parse_urdf(robot(kPrimitives), ".", "inline");
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.movable_joint(0).name, "lift");
  EXPECT_EQ(m.movable_joint(0).type, JointType::prismatic);
  EXPECT_EQ(m.movable_joint(0).upper, 0.4);
  EXPECT_EQ(m.movable_joint(0).max_velocity, 0.5);
  EXPECT_EQ(m.movable_joint(1).type, JointType::continuous);
  EXPECT_TRUE(std::isinf(m.movable_joint(1).upper));
  EXPECT_EQ(m.link(m.tool_link()).name, "tip");  // no tool0: the last link depth-first
  EXPECT_EQ(m.geometry_links().size(), 2u);
  const Link& slider = m.link(m.link_index("slider"));
  ASSERT_EQ(slider.shapes.size(), 2u);
  EXPECT_EQ(slider.shapes[0].shape.type, ShapeType::cylinder);
  EXPECT_EQ(slider.shapes[1].shape.type, ShapeType::sphere);
  EXPECT_NEAR(slider.shapes[1].X_LS.t.z, 0.3, 1e-15);
  // Hull spans the cylinder (z -0.25) to the sphere's top (0.38), at least.
  EXPECT_LE(slider.hull.bounds().min.z, -0.25);
  EXPECT_GE(slider.hull.bounds().max.z, 0.38);
  const Link& base = m.link(0);
  EXPECT_NEAR(base.hull.volume(), 0.4 * 0.4 * 0.2, 1e-12);
  EXPECT_NEAR(base.hull.bounds().max.z, 0.2, 1e-12);
  // By hand: lift 0.1 raises the slider to z = 0.3; the wheel sits 0.3 above it and 0.1 along x,
  // turned by pi/2 about y; spin 0.5 turns the tip offset (0, 0.2, 0) about the wheel's z = world x.
  const std::vector<double> q{0.1, 0.5};
  const auto X = m.link_poses(q);
  EXPECT_POSE_NEAR(X[m.link_index("slider")], Pose::translation({0, 0, 0.3}), 1e-12);
  const Mat3 R_wheel = Mat3::from_rpy(0, pi / 2, 0) * Mat3::from_axis_angle({0, 0, 1}, 0.5);
  EXPECT_POSE_NEAR(X[m.link_index("wheel")], (Pose{R_wheel, {0.1, 0, 0.6}}), 1e-12);
  EXPECT_NEAR(norm(X[m.link_index("tip")].t - Vec3{0.1, 0.2 * std::cos(0.5), 0.6 + 0.2 * std::sin(0.5)}), 0, 1e-12);
}

TEST(Urdf, StlMeshWithScaleAndPackageNames) {
  const fs::path dir = temp_dir("stl");
  const std::string stl = testing::source_path("data/robots/ur5e/meshes/collision/wrist3.stl");
  fs::create_directories(dir / "my_pkg" / "meshes");
  fs::copy_file(stl, dir / "my_pkg" / "meshes" / "w.stl");
  write(dir / "my_pkg" / "urdf" / "r.urdf",
        robot(R"(<link name="a"><collision><geometry><mesh filename="package://my_pkg/meshes/w.stl" scale="2 2 2"/></geometry></collision></link>
                 <link name="b"><collision><geometry><mesh filename="../meshes/w.stl"/></geometry></collision></link>
                 <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>)"));
  const RobotModel m = load_urdf((dir / "my_pkg" / "urdf" / "r.urdf").string());
  const TriangleMesh raw = *load_mesh_file(stl);
  ASSERT_GT(raw.triangles.size(), 10u);
  const Link& a = m.link(m.link_index("a"));
  const Link& b = m.link(m.link_index("b"));
  ASSERT_EQ(a.shapes.size(), 1u);
  ASSERT_EQ(a.shapes[0].shape.type, ShapeType::mesh);
  EXPECT_EQ(a.shapes[0].shape.mesh->vertices.size(), raw.vertices.size());
  for (size_t i = 0; i < raw.vertices.size(); ++i) EXPECT_EQ(a.shapes[0].shape.mesh->vertices[i], 2.0 * raw.vertices[i]);
  EXPECT_NEAR(a.hull.volume(), 8 * b.hull.volume(), 1e-9 * a.hull.volume());
  EXPECT_EQ(resolve_mesh_filename("file:///x/y.stl", "/somewhere"), "/x/y.stl");
  EXPECT_EQ(resolve_mesh_filename("package://nowhere/m/y.stl", "/tmp/d"), "/tmp/d/m/y.stl");
  EXPECT_EQ(resolve_mesh_filename("/abs.stl", "/tmp/d"), "/abs.stl");
}

TEST(Urdf, ColladaMeshHonoursUnitAndKeepsZUp) {
  // A tetrahedron written in centimetres with Z_UP: loaded in metres and not rotated to Y-up.
  const fs::path dir = temp_dir("dae");
  write(dir / "tet.dae", R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tet" name="tet"><mesh>
      <source id="pos"><float_array id="pos-a" count="12">0 0 0 10 0 0 0 20 0 0 0 30</float_array>
        <technique_common><accessor source="#pos-a" count="4" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
      <triangles count="4"><input semantic="VERTEX" source="#verts" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#tet"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)");
  const TriangleMesh m = *load_mesh_file((dir / "tet.dae").string());
  ASSERT_EQ(m.triangles.size(), 4u);
  Aabb box;
  for (const Vec3& v : m.vertices) box.extend(v);
  EXPECT_NEAR(box.max.x, 0.1, 1e-6);
  EXPECT_NEAR(box.max.y, 0.2, 1e-6);
  EXPECT_NEAR(box.max.z, 0.3, 1e-6);
  EXPECT_NEAR(box.min.z, 0, 1e-6);
}

TEST(Urdf, BuiltinsLoadWithTheirGeometry) {
  for (const std::string& name : builtin_robot_names()) {
    SCOPED_TRACE(name);
    const RobotModel m = load_builtin_robot(name);
    EXPECT_EQ(m.dof(), 6);
    EXPECT_GE(m.geometry_links().size(), 7u);
    for (const int l : m.geometry_links()) {
      EXPECT_EQ(m.link(l).hull.validate(1e-9), "") << m.link(l).name;
      EXPECT_GT(m.link(l).hull.volume(), 1e-5) << m.link(l).name;
      for (const CollisionShape& s : m.link(l).shapes) {
        std::vector<Vec3> points;
        append_conservative_points(s.shape, s.X_LS, points);
        for (const Vec3& v : points) EXPECT_TRUE(m.link(l).hull.contains(v, 1e-9));
      }
    }
  }
}

TEST(Urdf, ErrorsNameFileLinkJointAndMesh) {
  const fs::path dir = temp_dir("errors");
  auto parse = [&](const std::string& body) { return testing::error_of([&] { parse_urdf(robot(body), dir.string(), "r.urdf"); }); };
  EXPECT_EQ(parse(R"(<link name="a"><collision><geometry><mesh filename="nope.stl"/></geometry></collision></link>)"),
            "r.urdf: link 'a': mesh 'nope.stl': " + (dir / "nope.stl").string() + ": mesh file not found");
  write(dir / "bad.stl", "solid x\nendsolid x\n");
  EXPECT_EQ(parse(R"(<link name="a"><collision><geometry><mesh filename="bad.stl"/></geometry></collision></link>)")
                .rfind("r.urdf: link 'a': mesh 'bad.stl': " + (dir / "bad.stl").string() + ": ", 0),
            0u);
  EXPECT_EQ(parse(R"(<link name="a"/><link name="b"/><joint name="f" type="floating"><parent link="a"/><child link="b"/></joint>)"),
            "r.urdf: joint 'f': floating joints are not supported");
  EXPECT_EQ(parse(R"(<link name="a"/><link name="b"/><joint name="p" type="planar"><parent link="a"/><child link="b"/></joint>)"),
            "r.urdf: joint 'p': planar joints are not supported");
  EXPECT_EQ(parse(R"(<link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="continuous"><parent link="a"/><child link="b"/></joint>
      <joint name="j2" type="continuous"><parent link="a"/><child link="c"/><mimic joint="j1"/></joint>)"),
            "r.urdf: joint 'j2': mimic joints are not supported");
  EXPECT_EQ(parse(R"(<link name="a"/><link name="b"/><joint name="z" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint>)"),
            "r.urdf: joint 'z' has a zero or invalid axis");
  // urdfdom itself rejects several roots (RobotModel's own tree checks are tested in kinematics_test).
  EXPECT_EQ(parse(R"(<link name="a"/><link name="b"/>)"), "r.urdf: not a valid URDF (urdfdom rejected it; see its message above)");
  EXPECT_EQ(parse(R"(<link name="a"><collision><geometry><sphere radius="-1"/></geometry></collision></link>)"),
            "r.urdf: link 'a': sphere radius must be positive, got -1.000000");
  EXPECT_EQ(parse("<nonsense"), "r.urdf: not a valid URDF (urdfdom rejected it; see its message above)");
  EXPECT_EQ(testing::error_of([&] { load_urdf((dir / "missing.urdf").string()); }),
            (dir / "missing.urdf").string() + ": cannot open URDF file");
  EXPECT_EQ(testing::error_of([&] { parse_urdf(robot(kPrimitives), ".", "r.urdf", "nolink"); }),
            "r.urdf: tool link 'nolink' not found");
  EXPECT_EQ(testing::error_of([] { load_builtin_robot("kuka"); }),
            "unknown builtin robot 'kuka' (builtin robots: rx130, rx160, ur5e, ur10e)");
}

}  // namespace
}  // namespace cellwatch
