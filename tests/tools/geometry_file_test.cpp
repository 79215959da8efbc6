// The dump's geometry file (tools/geometry_file.h): cycles of the paper cell written through the
// report's line and read back, every vertex and triangle bit for bit the engine's; identical
// arrays stored once; damaged files refused with the file and what is wrong.
#include "tools/geometry_file.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "engine/report_json.h"
#include "engine/scenario.h"
#include "engine/simulated_input.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"
#include "tests/support/errors.h"
#include "tests/support/property.h"
#include "tests/support/temp_dir.h"

namespace cellwatch {
namespace {

using nlohmann::json;

// A copy of one of the engine's polytopes as the dump takes it (the report is reused each cycle).
struct Expected {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
};
Expected copy_of(const ConvexPolytope& p) {
  return {std::vector<Vec3>(p.vertices().begin(), p.vertices().end()), p.triangles()};
}

void expect_same(const tools::GeometryFile& g, const json& mesh, const Expected& e, const std::string& where) {
  ASSERT_TRUE(mesh["vertices"].is_number_integer() && mesh["faces"].is_number_integer()) << where << ": " << mesh.dump();
  const std::vector<Vec3> v = g.vertices(mesh["vertices"].get<long>());
  ASSERT_EQ(v.size(), e.vertices.size()) << where;
  for (size_t i = 0; i < v.size(); ++i)
    for (const auto c : {&Vec3::x, &Vec3::y, &Vec3::z})
      ASSERT_EQ(std::bit_cast<std::uint64_t>(v[i].*c), std::bit_cast<std::uint64_t>(e.vertices[i].*c)) << where << " vertex " << i;
  EXPECT_EQ(g.faces(mesh["faces"].get<long>()), e.faces) << where;
}

TEST(GeometryFile, PaperCellCyclesReadBackBitForBit) {
  const std::string path = testing::source_path("scenarios/paper_cell.yaml");
  Scenario sc = load_scenario(path);
  const std::unique_ptr<Engine> engine = make_engine(sc, path, -1, true);
  CellSimulation sim(sc.cell);
  std::optional<SimulatedRobot> robot;
  robot.emplace(sim, *sc.robot);
  SimulatedInput input(sc, sim, &*robot);
  const std::string file = testing::temp_dir() + "/run.geom";

  // Frames 250-252 (the worker near the robot: fused objects), then 250 again.
  const int frames[] = {250, 251, 252, 250};
  std::vector<std::string> lines;
  std::vector<std::vector<Expected>> fused, known, zones;
  long meshes = 0, blocks_before_repeat = 0, repeat_blocks = 0;
  {
    tools::GeometryFileWriter writer(file);
    for (const int k : frames) {
      if (k == 250 && !lines.empty()) blocks_before_repeat = writer.blocks();
      const CycleReport& r = engine->process(input.frame(k, true));
      lines.push_back(to_json_line(r, true, {}, nullptr, {}, lines.empty() ? engine.get() : nullptr, &writer));
      fused.emplace_back();
      known.emplace_back();
      zones.emplace_back();
      for (const FusedObject& o : r.fused_objects) fused.back().push_back(copy_of(o.polytope));
      for (const FusedObject& o : r.known_volumes) known.back().push_back(copy_of(o.polytope));
      for (const ConvexPolytope& z : r.safety_zones) zones.back().push_back(copy_of(z));
      meshes += static_cast<long>(r.fused_objects.size() + r.known_volumes.size() + r.safety_zones.size());
    }
    repeat_blocks = writer.blocks() - blocks_before_repeat;
    writer.flush();
  }
  const tools::GeometryFile g(file);
  EXPECT_LT(g.blocks(), 2 * meshes) << "zones repeat across cycles: fewer arrays than meshes";
  int fused_seen = 0;
  for (size_t c = 0; c < lines.size(); ++c) {
    const json line = json::parse(lines[c]);
    const std::string where = "cycle " + std::to_string(c);
    ASSERT_EQ(line["safety_zones"].size(), zones[c].size()) << where;
    ASSERT_EQ(line["known_volumes"].size(), known[c].size()) << where;
    ASSERT_EQ(line["fused_objects"].size(), fused[c].size()) << where;
    for (size_t i = 0; i < zones[c].size(); ++i) expect_same(g, line["safety_zones"][i], zones[c][i], where + " zone " + std::to_string(i));
    for (size_t i = 0; i < known[c].size(); ++i) expect_same(g, line["known_volumes"][i], known[c][i], where + " known " + std::to_string(i));
    for (size_t i = 0; i < fused[c].size(); ++i) expect_same(g, line["fused_objects"][i], fused[c][i], where + " fused " + std::to_string(i));
    fused_seen += static_cast<int>(fused[c].size());
  }
  EXPECT_GT(fused_seen, 0) << "the window should hold fused objects";
  // The cell's fixed geometry (first line) too.
  const json cell = json::parse(lines[0])["cell"];
  expect_same(g, cell["surveilled_space"], copy_of(engine->surveilled_space()), "S");
  for (size_t s = 0; s < engine->sensors().size(); ++s)
    expect_same(g, cell["sensors"][s]["frustum"], copy_of(engine->sensors()[s].frustum()), "frustum " + std::to_string(s));
  // Frame 250 again: what the engine computes alike (fused objects, known volumes, the triangles of
  // refitted zones) is stored once; refitted zones' vertices depend on the cycle before.
  EXPECT_LT(repeat_blocks, 2 * static_cast<long>(zones[3].size() + known[3].size() + fused[3].size()));
  std::printf("%ld meshes in %zu cycles, %ld blocks; the repeated frame added %ld\n", meshes, lines.size(), g.blocks(), repeat_blocks);
}

TEST(GeometryFile, EqualArraysAreOneBlockAndKindsAreApart) {
  const std::string file = testing::temp_dir() + "/g.geom";
  const ConvexPolytope box = ConvexPolytope::box(Pose{}, {1, 2, 3});
  const std::vector<std::array<int, 3>> t = box.triangles();
  tools::GeometryFileWriter w(file);
  const long v = w.vertices(box.vertices()), f = w.faces(t);
  EXPECT_EQ(w.vertices(box.vertices()), v);
  EXPECT_EQ(w.faces(t), f);
  EXPECT_NE(v, f);
  const long empty_v = w.vertices({}), empty_f = w.faces({});
  EXPECT_NE(empty_v, empty_f) << "an empty vertex array and an empty face array are not one block";
  EXPECT_EQ(w.blocks(), 4);
  w.flush();
  const tools::GeometryFile g(file);
  EXPECT_EQ(g.blocks(), 4);
  EXPECT_TRUE(g.vertices(empty_v).empty());
  EXPECT_TRUE(g.faces(empty_f).empty());
  EXPECT_EQ(g.faces(f), t);
  EXPECT_EQ(testing::error_of([&] { g.faces(v); }), file + ": block 0 holds vertices, not faces");
  EXPECT_EQ(testing::error_of([&] { g.vertices(4); }), file + ": no block 4 (the file has 4)");
}

TEST(GeometryFile, DamagedFilesAreRefusedNamingWhatIsWrong) {
  const std::string dir = testing::temp_dir();
  std::string good;
  {
    tools::GeometryFileWriter w(dir + "/good.geom");
    w.vertices(ConvexPolytope::box(Pose{}, {1, 1, 1}).vertices());
    w.flush();
    std::ifstream in(dir + "/good.geom", std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_EQ(good.size(), 16u + 8u + 8u * 24u);  // 216 bytes
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
    return dir + "/" + name;
  };
  std::string p = write("short.geom", good.substr(0, good.size() - 8));
  EXPECT_EQ(testing::error_of([&] { (void)tools::GeometryFile{p}; }), p + ": block 0 at byte 16 runs past the end of the file (208 bytes)");
  p = write("header.geom", good + "abc");
  EXPECT_EQ(testing::error_of([&] { (void)tools::GeometryFile{p}; }), p + ": truncated block header at byte 216");
  std::string bytes = good;
  bytes[0] = 'X';
  p = write("magic.geom", bytes);
  EXPECT_EQ(testing::error_of([&] { (void)tools::GeometryFile{p}; }), p + ": not a cellwatch geometry file (no CWGEOM header)");
  bytes = good;
  bytes[8] = 2;
  p = write("version.geom", bytes);
  EXPECT_EQ(testing::error_of([&] { (void)tools::GeometryFile{p}; }), p + ": geometry file version 2, this cellwatch reads version 1");
  bytes = good;
  bytes[16] = 7;
  p = write("kind.geom", bytes);
  EXPECT_EQ(testing::error_of([&] { (void)tools::GeometryFile{p}; }), p + ": block 0 at byte 16 has the unknown kind 7");
  EXPECT_EQ(testing::error_of([&] { (void)tools::GeometryFile{dir + "/none.geom"}; }), dir + "/none.geom: cannot read the geometry file");
  EXPECT_EQ(tools::geometry_path("out/run.jsonl"), "out/run.geom");
  EXPECT_EQ(tools::geometry_path("report"), "report.geom");
}

}  // namespace
}  // namespace cellwatch
