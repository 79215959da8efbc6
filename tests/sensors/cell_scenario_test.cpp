#include "sensors/cell_scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "sensors/cell_simulation.h"
#include "sensors/surveilled_space.h"
#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::error_of;

// Joint centres of the RX130 along the scenarios' trajectory (shoulder, elbow, wrist, flange at
// the four distinct waypoints; forward kinematics of the builtin DH model, computed offline).
TEST(CellScenario, PaperCellLoads) {
  const CellScenario sc = load_cell_scenario(testing::source_path("scenarios/paper_cell.yaml"));
  ASSERT_EQ(sc.sensors.size(), 2u);
  for (const Sensor& s : sc.sensors) {
    EXPECT_EQ(s.width(), 160);
    EXPECT_EQ(s.height(), 120);
    EXPECT_EQ(s.depth_kind(), DepthKind::radial);
    EXPECT_EQ(s.min_range(), 0.2);
    EXPECT_EQ(s.max_range(), 7.5);
    // 40 degrees across the footprints.
    EXPECT_NEAR(2 * std::atan(80 / s.intrinsics().fx) * 180 / M_PI, 40, 1e-9);
  }
  EXPECT_EQ(sc.noise[0].sigma, 0.01);
  EXPECT_EQ(sc.noise[0].flying_pixels, 0.5);
  EXPECT_EQ(sc.run.frames, 1500);
  EXPECT_EQ(sc.run.rate_hz, 15);
  EXPECT_EQ(sc.run.seed, 1u);
  EXPECT_TRUE(sc.robot.exists());
  EXPECT_EQ(sc.robot["model"].as_string(), "builtin:rx130");
  EXPECT_TRUE(sc.engine.exists());  // parsed by engine/scenario.h
  int persons = 0;
  for (size_t i = 0; i < sc.objects.size(); ++i) {
    EXPECT_EQ(sc.objects[i].id(), static_cast<int>(i));
    persons += sc.objects[i].is_person() ? 1 : 0;
  }
  EXPECT_EQ(persons, 1);
}

// Every ray of every sensor returns within range (the floor and fence close the cell), so no pixel
// is unknown without noise. (That the robot stays inside S is checked in tests/engine.)
TEST(CellScenario, EveryPixelReturns) {
  for (const char* file : {"scenarios/paper_cell.yaml", "scenarios/eight_sensors.yaml"}) {
    const CellScenario sc = load_cell_scenario(testing::source_path(file));
    CellSimulation sim(sc);
    std::vector<DepthImage> depth;
    std::vector<IdImage> ids;
    for (int frame : {0, 400}) {
      sim.render_frame(frame, depth, ids, false);
      for (const DepthImage& d : depth)
        for (float x : d.pixels) ASSERT_FALSE(std::isnan(x)) << file;
    }
  }
  EXPECT_EQ(load_cell_scenario(testing::source_path("scenarios/eight_sensors.yaml")).sensors.size(), 8u);
}

TEST(CellSimulation, FramesAreDeterministicAndNoiseCanBeOff) {
  const CellScenario sc = load_cell_scenario(testing::source_path("scenarios/paper_cell.yaml"));
  CellSimulation a(sc), b(sc);
  std::vector<DepthImage> da, db, clean;
  std::vector<IdImage> ia, ib, ic;
  a.render_frame(320, da, ia);
  b.render_frame(320, db, ib);
  a.render_frame(320, clean, ic, false);
  int noisy = 0;
  for (size_t s = 0; s < da.size(); ++s) {
    EXPECT_EQ(ia[s].pixels, ib[s].pixels);
    EXPECT_EQ(ia[s].pixels, ic[s].pixels);  // ids are ground truth
    for (size_t k = 0; k < da[s].size(); ++k) {
      const float x = da[s].pixels[k], y = db[s].pixels[k];
      EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y)));
      noisy += x != clean[s].pixels[k] ? 1 : 0;
    }
  }
  EXPECT_GT(noisy, 0);
  // The person (object 'worker') is in the cell at t = 320 / 15 s and seen.
  int worker = -1;
  for (const SceneObject& o : sc.objects)
    if (o.name() == "worker") worker = o.id();
  int seen = 0;
  for (const IdImage& i : ic)
    for (int32_t id : i.pixels) seen += id == worker ? 1 : 0;
  EXPECT_GT(seen, 50);
}

const char* kBase = R"(cell: {clip_box: {min: [0, 0, 0], max: [4, 4, 3]}}
sensors:
  - name: cam0
    resolution: [160, 120]
    fov_deg: [40, 30]
    depth: radial
    range: [0.2, 7.5]
    pose: {position: [0.1, 0.1, 2.9], look_at: [2, 2, 1]}
    noise: {sigma: 0.01, dropout: 0.001}
objects:
  - {name: table, box: {center: [2, 2, 0.4], size: [1, 1, 0.8], rpy: [0, 0, 0.2]}}
  - name: cart
    box: {size: [0.5, 0.5, 1.0]}
    motion: [{t: 0, position: [1, 1, 0.5]}, {t: 4, position: [3, 1, 0.5]}]
  - {name: worker, person: {path: [[0, 0], [4, 4]], speed: 1.2}}
run: {frames: 10, rate_hz: 15, seed: 3}
)";

// Replaces `from` (which must occur) by `to` in the base scenario and returns the load error.
std::string error_with(const std::string& from, const std::string& to) {
  std::string text = kBase;
  const size_t at = text.find(from);
  if (at == std::string::npos) return "test bug: '" + from + "' not in the base scenario";
  text.replace(at, from.size(), to);
  return error_of([&] { parse_cell_scenario(ConfigNode::parse(text, "cell.yaml")); });
}

TEST(CellScenario, ErrorsNameFileKeyAndValue) {
  EXPECT_EQ(error_with("seed: 3", "seed: 3"), "");
  const std::pair<std::pair<const char*, const char*>, const char*> cases[] = {
      {{"run:", "rn:"}, "cell.yaml: rn: unknown key 'rn' (allowed here: cell, sensors, robot, objects, run, engine, live, faults)"},
      {{"max: [4, 4, 3]", "max: [4, -4, 3]"},
       "cell.yaml: cell.clip_box: expected min < max on every axis, got {min: [0, 0, 0], max: [4, -4, 3]}"},
      {{"resolution: [160, 120]", "resolution: [160.5, 120]"},
       "cell.yaml: sensors[0].resolution[0]: expected an integer, got 160.5"},
      {{"resolution: [160, 120]", "resolution: [160]"},
       "cell.yaml: sensors[0].resolution: expected 2 numbers, got [160]"},
      {{"resolution: [160, 120]", "resolution: [0, 120]"},
       "cell.yaml: sensors[0].resolution[0]: expected an integer in [1, 16384], got 0"},
      {{"resolution: [160, 120]", "resolution: [16384, 12288]"},
       "cell.yaml: sensors[0].resolution: 16384 x 12288 = 201326592 pixels is more than a sensor may have (16777216, "
       "4096 x 4096)"},
      {{"fov_deg: [40, 30]", "fov_deg: [200, 30]"},
       "cell.yaml: sensors[0].fov_deg: horizontal field of view must be in (0, 180) degrees, got 200 ([200, 30])"},
      {{"fov_deg: [40, 30]", "intrinsics: {fx: 200, fy: 200, cx: 80, cy: 60}\n    fov_deg: [40, 30]"},
       "cell.yaml: sensors[0].intrinsics: give either fov_deg or intrinsics, not both"},
      {{"fov_deg: [40, 30]", "intrinsics: {fx: -200, fy: 200, cx: 80, cy: 60}"},
       "cell.yaml: sensors[0].intrinsics.fx: expected a positive number, got -200"},
      {{"fov_deg: [40, 30]", "intrinsics: {fx: 200, fy: 200, cx: 80}"},
       "cell.yaml: sensors[0].intrinsics.cy: missing (expected a number)"},
      {{"    fov_deg: [40, 30]\n", ""},
       "cell.yaml: sensors[0].fov_deg: missing (give fov_deg: [horizontal, vertical] or intrinsics: {fx, fy, cx, cy})"},
      {{"depth: radial", "depth: spherical"}, "cell.yaml: sensors[0].depth: expected radial or planar, got spherical"},
      {{"range: [0.2, 7.5]", "range: [0.2, -1]"},
       "cell.yaml: sensors[0].range: expected [min, max] with 0 < min < max, got [0.2, -1]"},
      {{"look_at: [2, 2, 1]", "look_at: [0.1, 0.1, 1]"},
       "cell.yaml: sensors[0].pose.look_at: look_at: the view direction is (anti)parallel to up, image up is undefined "
       "(look_at [0.1, 0.1, 1], position [0.1, 0.1, 2.9])"},
      {{"look_at: [2, 2, 1]", "look_at: [2, 2, 1], rpy: [0, 0, 0]"},
       "cell.yaml: sensors[0].pose.rpy: give either look_at or rpy, not both"},
      {{"pose: {position: [0.1, 0.1, 2.9], look_at: [2, 2, 1]}",
        "pose: {matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1.1, 0], [0, 0, 0, 1]]}"},
       "cell.yaml: sensors[0].pose.matrix: rotation is not orthonormal (|R^T R - I|, |det R - 1| up to 0.21), got [[1, "
       "0, 0, 0], [0, 1, 0, 0], [0, 0, 1.1, 0], [0, 0, 0, 1]]"},
      {{"dropout: 0.001", "dropout: 2"},
       "cell.yaml: sensors[0].noise: sensor 'cam0': noise dropout must be in [0, 1], got 2"},
      {{"dropout: 0.001", "drop: 0.001"},
       "cell.yaml: sensors[0].noise.drop: unknown key 'drop' (allowed here: sigma, sigma_per_m, dropout, outliers, "
       "flying_pixels, flying_pixel_jump)"},
      {{"dropout: 0.001", "flying_pixels: maybe"},
       "cell.yaml: sensors[0].noise.flying_pixels: expected true, false or a probability in [0, 1], got maybe"},
      {{"name: cam0", "name: cam/0"},
       "cell.yaml: sensors[0]: sensor 'cam/0': name may only use letters, digits, '_', '-' and '.' (not first)"},
      {{"name: cam0", "name: cam0\n    fps: 30"},
       "cell.yaml: sensors[0].fps: unknown key 'fps' (allowed here: name, resolution, fov_deg, intrinsics, depth, "
       "range, pose, noise)"},
      // Both problems at once: the loader reads on after the first.
      {{"sensors:\n", "sensors: []\nx:\n"},
       "cell.yaml: x: unknown key 'x' (allowed here: cell, sensors, robot, objects, run, engine, live, faults)\n"
       "cell.yaml: sensors: expected a list of at least one sensor, got []"},
      {{"size: [1, 1, 0.8]", "size: [1, 0, 0.8]"},
       "cell.yaml: objects[0].box.size: expected 3 positive edge lengths, got [1, 0, 0.8]"},
      {{"box: {center: [2, 2, 0.4]", "sphere: {radius: 1}, box: {center: [2, 2, 0.4]"},
       "cell.yaml: objects[0].sphere: an object has one shape, got box and sphere"},
      {{"{name: table, box:", "{name: table, cone:"},
       "cell.yaml: objects[0].cone: unknown key 'cone' (allowed here: name, box, sphere, cylinder, capsule, mesh, "
       "person, motion)"},
      {{"{t: 4, position", "{t: 0, position"},
       "cell.yaml: objects[1].motion[1].t: waypoint times must increase, got 0 after 0"},
      {{"box: {size: [0.5, 0.5, 1.0]}", "box: {center: [1, 1, 1], size: [0.5, 0.5, 1.0]}"},
       "cell.yaml: objects[1].box.center: give either center or the object's motion, not both (motion moves the "
       "centre)"},
      {{"box: {size: [0.5, 0.5, 1.0]}\n    motion: [{t: 0, position: [1, 1, 0.5]}, {t: 4, position: [3, 1, 0.5]}]",
        "box: {size: [0.5, 0.5, 1.0]}"},
       "cell.yaml: objects[1].box.center: missing (expected 3 numbers)"},
      {{"speed: 1.2}", "speed: 0}"}, "cell.yaml: objects[2].person.speed: expected a positive number, got 0"},
      {{"path: [[0, 0], [4, 4]]", "path: [[0, 0], [4]]"},
       "cell.yaml: objects[2].person.path[1]: expected [x, y] or [x, y, z], got [4]"},
      {{"speed: 1.2}", "speed: 1.2, height: 3}"},
       "cell.yaml: objects[2].person: person: height must be in [0.5, 2.5] m, got 3"},
      {{"name: worker", "name: table"}, "cell.yaml: objects[2].name: duplicate object name 'table'"},
      {{"frames: 10", "frames: 0"}, "cell.yaml: run.frames: expected an integer in [1, 100000000], got 0"},
      {{"rate_hz: 15", "rate_hz: -15"}, "cell.yaml: run.rate_hz: expected a positive number, got -15"},
      {{"seed: 3", "seed: -3"}, "cell.yaml: run.seed: expected an integer in [0, 2147483647], got -3"},
  };
  for (const auto& [edit, message] : cases) EXPECT_EQ(error_with(edit.first, edit.second), message) << edit.second;
  // Independent mistakes in a sensor, an object and the run section: all of them, in file order.
  {
    std::string text = kBase;
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"dropout: 0.001", "dropout: 2"},
                                   {"size: [1, 1, 0.8]", "size: [1, 0, 0.8]"}, {"rate_hz: 15", "rate_hz: -15"}}) {
      ASSERT_NE(text.find(from), std::string::npos) << from;
      text.replace(text.find(from), from.size(), to);
    }
    EXPECT_EQ(error_of([&] { parse_cell_scenario(ConfigNode::parse(text, "cell.yaml")); }),
              "cell.yaml: sensors[0].noise: sensor 'cam0': noise dropout must be in [0, 1], got 2\n"
              "cell.yaml: objects[0].box.size: expected 3 positive edge lengths, got [1, 0, 0.8]\n"
              "cell.yaml: run.rate_hz: expected a positive number, got -15");
  }
  // A second sensor with the same name.
  std::string two = kBase;
  const size_t s0 = two.find("  - name: cam0"), s1 = two.find("objects:");
  two.insert(s1, two.substr(s0, s1 - s0));
  EXPECT_EQ(error_of([&] { parse_cell_scenario(ConfigNode::parse(two, "cell.yaml")); }),
            "cell.yaml: sensors[1].name: duplicate sensor name 'cam0'");
}

TEST(CellScenario, MeshObjectsAreCentredOnTheirCentroidAndPathsAreRelative) {
  const std::string dir = testing::temp_dir();
  std::ofstream(dir + "/tet.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  std::string text = kBase;
  text.insert(text.find("run:"), "  - {name: part, mesh: {file: tet.obj, scale: 2, center: [1, 2, 3]}}\n");
  std::ofstream(dir + "/cell.yaml") << text;
  const CellScenario sc = load_cell_scenario(dir + "/cell.yaml");
  const SceneObject& part = sc.objects.back();
  EXPECT_EQ(part.part_shape(0).type, ShapeType::mesh);
  EXPECT_NEAR(part.part_shape(0).volume(), 8.0 / 6, 1e-12);
  // The tetrahedron's centroid (0.5, 0.5, 0.5 after scaling) sits at `center`.
  EXPECT_TRUE(part.contains({1, 2, 3}, 0));
  EXPECT_TRUE(part.contains(Vec3{1, 2, 3} + Vec3{-0.45, -0.45, -0.45}, 0));
  EXPECT_FALSE(part.contains(Vec3{1, 2, 3} + Vec3{-0.55, -0.55, -0.55}, 0));
  text.replace(text.find("tet.obj"), 7, "missing.obj");
  std::ofstream(dir + "/cell.yaml") << text;
  const std::string e = error_of([&] { load_cell_scenario(dir + "/cell.yaml"); });
  EXPECT_EQ(e.rfind(dir + "/cell.yaml: objects[3].mesh.file: " + dir + "/missing.obj: cannot read mesh", 0), 0u) << e;
}

}  // namespace
}  // namespace cellwatch
