// `cellwatch run` end to end: the report follows DESIGN.md's format (one JSON object per cycle
// with its keys; with --dump the geometry), and the summary is printed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "tests/support/property.h"
#include "tests/support/temp_dir.h"
#include "tests/tools/cellwatch_cli.h"
#include "tests/tools/report_geometry.h"

namespace cellwatch {
namespace {

std::string run(const std::string& args, int& status) { return testing::cellwatch_cli("run " + args, status); }

void expect_mesh(const nlohmann::json& m) {
  ASSERT_TRUE(m.contains("vertices"));
  ASSERT_TRUE(m.contains("faces"));
  ASSERT_GE(m["vertices"].size(), 4u);
  for (const auto& v : m["vertices"]) ASSERT_EQ(v.size(), 3u);
  for (const auto& f : m["faces"]) {
    ASSERT_EQ(f.size(), 3u);
    for (const auto& i : f) ASSERT_LT(i.get<size_t>(), m["vertices"].size());
  }
}

TEST(RunCommand, ReportAndDumpFollowTheDesign) {
  const auto report = std::filesystem::temp_directory_path() / ("cellwatch_run_" + std::to_string(::getpid()) + ".jsonl");
  int status = 0;
  const std::string out =
      run(testing::source_path("scenarios/paper_cell.yaml") + " --frames 4 --dump --report " + report.string(), status);
  ASSERT_EQ(status, 0) << out;
  for (const char* line : {"cycles ", "stages ", "safe ", "collisions ", "min distance", "pseudo ", "soundness "})
    EXPECT_NE(out.find(line), std::string::npos) << "summary line '" << line << "' missing:\n" << out;
  std::vector<nlohmann::json> lines;
  {
    std::ifstream in(report);
    std::string text;
    while (std::getline(in, text)) lines.push_back(nlohmann::json::parse(text));
  }
  // The meshes are in the geometry file beside the report, named by the first line.
  ASSERT_FALSE(lines.empty());
  const auto geometry = report.parent_path() / report.stem().concat(".geom");
  EXPECT_EQ(lines[0].value("geometry", ""), geometry.filename().string());
  EXPECT_TRUE(lines[0]["safety_zones"][0]["vertices"].is_number_integer()) << "an id, not the array";
  testing::inline_geometry(lines, report.string());
  int n = 0;
  for (const nlohmann::json& j : lines) {
    EXPECT_EQ(j["frame"], n);
    EXPECT_NEAR(j["time"].get<double>(), n / 15.0, 1e-12);
    for (const char* key : {"safe", "reason", "min_distance", "closest", "collision", "velocity_scale", "ssm_speed_mps",
                            "counts", "stage_ms"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["safe"].get<bool>(), j["reason"].is_null());
    for (const char* key : {"segments", "fused", "known", "zones"}) EXPECT_TRUE(j["counts"].contains(key)) << key;
    EXPECT_EQ(j["counts"]["segments"].size(), 2u);
    double steps = 0;
    for (const char* key : {"zones", "virtual", "integrity", "sensors", "known", "fusion", "distance", "explain", "velocity"}) {
      EXPECT_TRUE(j["stage_ms"].contains(key)) << key;
      steps += j["stage_ms"][key].get<double>();
    }
    // Wall-clock shares: they add up to the cycle (the gaps between steps are microseconds).
    const double total = j["stage_ms"]["total"].get<double>();
    EXPECT_LE(steps, total * 1.0001);
    EXPECT_GE(steps, total * 0.95 - 0.05);
    EXPECT_EQ(j["counts"]["zones"].get<int>(), 66);  // 6 moving links x (q_now + 10 lookahead)
    ASSERT_EQ(j["safety_zones"].size(), 66u);
    for (const auto& z : j["safety_zones"]) expect_mesh(z);
    EXPECT_GT(j["known_volumes"].size(), 0u);
    for (const auto& k : j["known_volumes"]) expect_mesh(k);
    for (const auto& o : j["fused_objects"]) {
      expect_mesh(o);
      EXPECT_EQ(o["tuple"].size(), 2u);
    }
    if (!j["collision"].is_null()) {
      for (const char* key : {"config", "zone", "object"}) EXPECT_TRUE(j["collision"].contains(key));
    }
    ++n;
  }
  EXPECT_EQ(n, 4);
  std::filesystem::remove(report);
  std::filesystem::remove(geometry);
}

TEST(RunCommand, ReportsAreByteIdenticalAcrossThreadsAndRuns) {
  // The paper cell's first cycles with every geometry dump and no stage times: one thread, two
  // threads, two threads again. Fewer cycles in Debug (sanitizers are slow).
#ifdef NDEBUG
  const int frames = 100;
#else
  const int frames = 12;
#endif
  const auto tmp = std::filesystem::temp_directory_path() / ("cellwatch_determinism_" + std::to_string(::getpid()));
  std::string reports[3], geometry[3];
  const char* threads[3] = {"1", "2", "2"};
  const auto read = [](const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  for (int k = 0; k < 3; ++k) {
    // One directory per run, the same file names: the report names its geometry file.
    const auto dir = tmp / std::to_string(k);
    std::filesystem::create_directories(dir);
    int status = 0;
    const std::string out = run(testing::source_path("scenarios/paper_cell.yaml") + " --frames " + std::to_string(frames) +
                                    " --dump --no-timing --threads " + threads[k] + " --report " + (dir / "run.jsonl").string(),
                                status);
    ASSERT_EQ(status, 0) << out;
    reports[k] = read(dir / "run.jsonl");
    geometry[k] = read(dir / "run.geom");
  }
  std::filesystem::remove_all(tmp);
  ASSERT_EQ(std::count(reports[0].begin(), reports[0].end(), '\n'), frames);
  EXPECT_NE(reports[0].find("\"fused_objects\""), std::string::npos);
  // Not EXPECT_EQ on the texts: megabytes in a failure message.
  const auto first_difference = [](const std::string& a, const std::string& b) {
    return std::mismatch(a.begin(), a.end(), b.begin(), b.end()).first - a.begin();
  };
  EXPECT_TRUE(reports[0] == reports[1]) << "1 vs 2 threads differ at byte " << first_difference(reports[0], reports[1]);
  EXPECT_TRUE(reports[1] == reports[2]) << "two runs differ at byte " << first_difference(reports[1], reports[2]);
  EXPECT_GT(geometry[0].size(), 16u);
  EXPECT_TRUE(geometry[0] == geometry[1]) << "1 vs 2 threads: geometry differs at byte " << first_difference(geometry[0], geometry[1]);
  EXPECT_TRUE(geometry[1] == geometry[2]) << "two runs: geometry differs at byte " << first_difference(geometry[1], geometry[2]);
}

TEST(RunCommand, ConfigurationErrorsNameTheFileAndExitNonZero) {
  const auto bad = std::filesystem::temp_directory_path() / ("cellwatch_bad_" + std::to_string(::getpid()) + ".yaml");
  std::ifstream src(testing::source_path("scenarios/paper_cell.yaml"));
  std::string text((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
  const std::string from = "safety_margin: 0.15", to = "safety_margin: 0.05";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), to);
  std::ofstream(bad) << text;
  int status = 0;
  const std::string out = run(bad.string() + " --frames 1", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find(bad.string()), std::string::npos) << out;
  EXPECT_NE(out.find("safety_margin 0.05 m must exceed sensor cam0's known margin"), std::string::npos) << out;
  std::filesystem::remove(bad);
}

// Every count of the report is the cycle's own: frame 102 after frame 101 counts what frame
// 102 counts alone (counts.speck_pixels once added up over cycles).
TEST(RunCommand, CountsArePerCycle) {
  const std::string cell = testing::source_path("scenarios/paper_cell.yaml");
  const std::string dir = testing::temp_dir();
  int status = 0;
  std::string out = run(cell + " --start 101 --frames 2 --report " + dir + "/two.jsonl", status);
  ASSERT_EQ(status, 0) << out;
  out = run(cell + " --start 102 --frames 1 --report " + dir + "/one.jsonl", status);
  ASSERT_EQ(status, 0) << out;
  std::ifstream two(dir + "/two.jsonl"), one(dir + "/one.jsonl");
  std::string line, last;
  while (std::getline(two, line)) last = line;
  ASSERT_TRUE(std::getline(one, line));
  const auto after = nlohmann::json::parse(last), alone = nlohmann::json::parse(line);
  ASSERT_EQ(after["time"], alone["time"]);
  EXPECT_EQ(after["counts"], alone["counts"]);
  EXPECT_GT(alone["counts"]["speck_pixels"][0].get<int>() + alone["counts"]["speck_pixels"][1].get<int>(), 0)
      << "the noisy paper cell has specks in frame 102: " << line;
  std::filesystem::remove_all(dir);
}

TEST(RunCommand, TruePointsCountTheWorkersPointsInS) {
  // Two cycles while the worker is in the cell: the `true points` lines count sampled points in S
  // and name the objects they come from (the count of misses is measured, not asserted: README
  // "Noise, measured").
  const std::string cell = testing::source_path("scenarios/paper_cell.yaml");
  int status = 0;
  const std::string out = run(cell + " --start 330 --frames 2 --true-points 50 --no-timing", status);
  ASSERT_EQ(status, 0) << out;
  const size_t at = out.find("\ntrue points  ");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_GT(std::stol(out.substr(at + 14)), 0) << out;
  EXPECT_NE(out.find("  worker "), std::string::npos) << out;
  EXPECT_NE(out.find("outside every fused object: "), std::string::npos) << out;
}

// Values a command cannot use are errors naming the option, before any work (not a summary of
// nothing, a silently ignored thread count or a 1x1 picture).
TEST(RunCommand, BadCommandLineValuesAreErrorsNamingTheOption) {
  const std::string cell = testing::source_path("scenarios/paper_cell.yaml");
  const std::pair<std::string, std::string> cases[] = {
      {"run " + cell + " --frames 0", "--frames"},
      {"run " + cell + " --frames 1 --threads -3", "--threads"},
      {"replay " + cell + " " + testing::source_path("scenarios") + " --frames 0", "--frames"},
      {"record " + cell + " --frames 0 --out /tmp/never", "--frames"},
      {"picture " + cell + " --frame 0 --out /tmp/never.png --size 0", "--size"},
      {"picture " + cell + " --frame -1 --out /tmp/never.png", "--frame"},
      {"render " + cell + " --frame -2 --out /tmp/never", "--frame"},
  };
  for (const auto& [args, option] : cases) {
    int status = 0;
    const std::string out = testing::cellwatch_cli(args, status);
    EXPECT_NE(status, 0) << args << ": " << out;
    EXPECT_NE(out.find(option), std::string::npos) << args << ": " << out;
    EXPECT_EQ(out.find("cycles"), std::string::npos) << "no work was done: " << out;
  }
}

}  // namespace
}  // namespace cellwatch
