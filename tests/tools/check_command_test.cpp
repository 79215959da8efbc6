// `cellwatch check` end to end, and `cellwatch run`'s explanations of its stops: cells built to
// trigger each warning get it (with its numbers and fix), the paper cell gets none of them, and a
// file with several mistakes has all of them listed at once.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "tests/support/property.h"
#include "tests/tools/cellwatch_cli.h"

namespace cellwatch {
namespace {

std::string command(const std::string& args, int& status) { return testing::cellwatch_cli(args, status); }

std::filesystem::path write_cell(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("cellwatch_" + name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  return path;
}

// One camera over a floor, looking down at a slant; `range`, `clip_min_z`, noise and extra
// objects vary per test. The robot stands in the middle, still.
std::string cell(const std::string& range, const std::string& clip_min_z, const std::string& noise,
                 const std::string& pose, const std::string& extra_objects = "", int frames = 3) {
  return "cell: {clip_box: {min: [0, 0, " + clip_min_z + "], max: [4, 4, 2.5]}}\n"
         "sensors:\n"
         "  - {name: cam0, resolution: [64, 48], fov_deg: 60, depth: radial, range: " + range + ",\n"
         "     pose: " + pose + ", noise: " + noise + "}\n"
         "robot:\n"
         "  model: builtin:rx130\n"
         "  base: {position: [2, 2, 0]}\n"
         "  trajectory: [{t: 0, q: [0, 0.3, 1.2, 0, 1.0, 0]}]\n"
         "  safety_margin: 0.2\n"
         "objects:\n"
         "  - {name: floor, box: {center: [2, 2, -0.05], size: [8, 8, 0.1]}}\n" + extra_objects +
         "run: {frames: " + std::to_string(frames) + ", rate_hz: 10}\n";
}

const std::string kSlantPose = "{position: [0.2, 0.2, 2.4], look_at: [2.5, 2.5, 0.5]}";

TEST(CheckCommand, CameraSeeingBeyondItsRangeIsWarnedWithTheFix) {
  // A 60 degree camera 2.4 m up, looking across the cell: its upper corners see the floor far
  // beyond 3.5 m, and nothing else closes those rays.
  const auto path = write_cell("beyond", cell("[0.2, 3.5]", "0.1", "{}", kSlantPose));
  int status = 0;
  const std::string out = command("check " + path.string() + " --cycles 1", status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("warning [no_reading] cam0:"), std::string::npos) << out;
  EXPECT_NE(out.find("beyond the range (3.5 m)"), std::string::npos) << out;
  EXPECT_NE(out.find("cross the robot's working region"), std::string::npos) << out;
  EXPECT_NE(out.find("fix: raise sensors[0].range[1] (now 3.5 m)"), std::string::npos) << out;
  EXPECT_EQ(out.find("nearer than the minimum range"), std::string::npos) << out;
  std::filesystem::remove(path);
}

TEST(CheckCommand, WallNearerThanTheMinimumRangeIsWarned) {
  // A wall 0.25 m in front of the camera's left half, minimum range 0.5 m.
  const std::string wall = "  - {name: wall, box: {center: [0.45, 0.2, 2.4], size: [0.05, 0.6, 1.0], rpy: [0, 0, 0.785]}}\n";
  const auto path = write_cell("near", cell("[0.5, 10]", "0.1", "{}", kSlantPose, wall));
  int status = 0;
  const std::string out = command("check " + path.string() + " --cycles 1", status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("nearer than the minimum range (0.5 m)"), std::string::npos) << out;
  EXPECT_NE(out.find("lower sensors[0].range[0] (now 0.5 m)"), std::string::npos) << out;
  std::filesystem::remove(path);
}

TEST(CheckCommand, FloorInsideTheNoiseBandOfTheClipBoxIsWarned) {
  // The clip box floor at the floor's surface, 2 cm noise: readings scatter across it.
  // Looking down: every pixel sees the floor within range.
  const auto path = write_cell("band", cell("[0.2, 10]", "0.0", "{sigma: 0.02}", "{position: [1, 1, 2.4], look_at: [2, 2, 0]}"));
  int status = 0;
  const std::string out = command("check " + path.string() + " --cycles 1", status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("warning [noise_band] cam0:"), std::string::npos) << out;
  EXPECT_NE(out.find("clip box's floor (min z)"), std::string::npos) << out;
  EXPECT_NE(out.find("fix: move cell.clip_box.min[2] from 0 m to"), std::string::npos) << out;
  EXPECT_EQ(out.find("[no_reading]"), std::string::npos) << out;
  std::filesystem::remove(path);
}

TEST(CheckCommand, ThePaperCellHasNoFalseWarnings) {
  int status = 0;
  const std::string out = command("check " + testing::source_path("scenarios/paper_cell.yaml") + " --cycles 1", status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("the configuration is valid"), std::string::npos) << out;
  // Its true warnings (zones reaching a few cm outside S, S a seventh of the clip box) may stand.
  for (const char* w : {"[no_reading]", "[noise_band]", "[pixels]"})
    EXPECT_EQ(out.find(w), std::string::npos) << w << "\n" << out;
  EXPECT_NE(out.find("note cam0 needs robot.safety_margin above its known margin"), std::string::npos) << out;
}

TEST(CheckCommand, EveryConfigurationProblemIsListedAtOnce) {
  std::string text = cell("[0.2, 3.5]", "0.1", "{}", kSlantPose);
  // Three independent mistakes: a sensor's depth kind, an object's size, the run's rate.
  text.replace(text.find("depth: radial"), 13, "depth: sideways");
  text.replace(text.find("size: [8, 8, 0.1]"), 17, "size: [8, -8, 0.1]");
  text.replace(text.find("rate_hz: 10"), 11, "rate_hz: -1");
  const auto path = write_cell("errors", text);
  int status = 0;
  const std::string out = command("check " + path.string(), status);
  EXPECT_NE(status, 0) << out;
  for (const char* key : {"sensors[0].depth", "objects[0].box.size", "run.rate_hz"})
    EXPECT_NE(out.find(key), std::string::npos) << key << "\n" << out;
  std::filesystem::remove(path);
}

TEST(RunCommand, StopsByPixelsBeyondRangeAreExplainedInTheSummaryAndTheReport) {
  const auto path = write_cell("beyond_run", cell("[0.2, 3.5]", "0.1", "{}", kSlantPose));
  const auto report = std::filesystem::temp_directory_path() / ("cellwatch_beyond_" + std::to_string(::getpid()) + ".jsonl");
  int status = 0;
  const std::string out = command("run " + path.string() + " --report " + report.string(), status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("warning [no_reading] cam0:"), std::string::npos) << out;  // the check's warnings at start
  EXPECT_NE(out.find("main cause   pixels beyond range: 3 of 3 unsafe cycles"), std::string::npos) << out;
  EXPECT_NE(out.find("without a reading, beyond the 3.5 m range"), std::string::npos) << out;
  EXPECT_NE(out.find("fix: cam0 sees beyond its 3.5 m range: raise sensors[0].range[1]"), std::string::npos) << out;
  std::ifstream in(report);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    ASSERT_FALSE(j["collision"].is_null()) << line;
    const auto& ex = j["collision"]["explain"];
    ASSERT_EQ(ex["segments"].size(), 1u);
    const auto& s = ex["segments"][0];
    EXPECT_EQ(s["kind"], "beyond_range");
    EXPECT_GT(s["causes"]["beyond_range"].get<int>(), 0);
    EXPECT_EQ(s["box"].size(), 4u);
    EXPECT_TRUE(ex.contains("truth"));  // simulation: what the object holds
    ++n;
  }
  EXPECT_EQ(n, 3);
  std::filesystem::remove(path);
  std::filesystem::remove(report);
}

TEST(RunCommand, StopsByAFloorInTheNoiseBandAreExplainedAsSpecksAtTheBoundary) {
  // Two cameras over a floor that lies exactly at the clip box's floor, 2 cm noise: half the floor
  // readings fall inside the box every cycle, a layer the robot's base zone meets.
  std::string text = cell("[0.2, 10]", "0.0", "{sigma: 0.02}", "{position: [1, 1, 2.4], look_at: [2, 2, 0]}", "", 2);
  const std::string second =
      "  - {name: cam1, resolution: [64, 48], fov_deg: 60, depth: radial, range: [0.2, 10],\n"
      "     pose: {position: [3, 3, 2.4], look_at: [2, 2, 0]}, noise: {sigma: 0.02}}\n";
  text.insert(text.find("robot:"), second);
  const auto path = write_cell("band_run", text);
  int status = 0;
  const std::string out = command("run " + path.string(), status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("warning [noise_band] cam0:"), std::string::npos) << out;
  EXPECT_NE(out.find("main cause   specks at the clip box boundary: 2 of 2 unsafe cycles"), std::string::npos) << out;
  EXPECT_NE(out.find("pixels of surface within the noise band of the clip box's boundary"), std::string::npos) << out;
  EXPECT_NE(out.find("fix: cam0 measures a floor or wall within its noise band"), std::string::npos) << out;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cellwatch
