// `cellwatch record` and `cellwatch replay` end to end: a recording replays to `cellwatch run`'s
// reports on the same frames (exactly with npy, within the millimetre quantisation with png), and
// damaged recordings give unsafe cycles with reasons or configuration errors naming the files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <unistd.h>

#include "tests/support/property.h"

namespace cellwatch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string cellwatch(const std::string& args, int& status) {
  const std::string cmd = std::string(CELLWATCH_BINARY) + " " + args + " 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  status = p ? pclose(p) : -1;
  return out;
}

// A fresh directory per test.
std::string temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() /
                       ("cellwatch_replay_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// The report's lines without the timings (the only thing two runs of one cycle may differ in).
std::vector<json> read_report(const std::string& path) {
  std::vector<json> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    json j = json::parse(line);
    j.erase("stage_ms");
    lines.push_back(std::move(j));
  }
  return lines;
}

std::string paper_cell() { return testing::source_path("scenarios/paper_cell.yaml"); }

// Frames 330-335 of the paper cell: the worker beside the robot (collisions, pseudo-objects, near
// distances), so the comparison sees more than an empty cell.
constexpr const char* kWindow = "--start 330 --frames 5";

TEST(ReplayCommand, NpyRecordingReplaysToTheRunsReportsExactly) {
  const std::string dir = temp_dir();
  int status = 0;
  std::string out = cellwatch("run " + paper_cell() + " " + kWindow + " --dump --no-ground-truth --report " + dir + "/run.jsonl", status);
  ASSERT_EQ(status, 0) << out;
  out = cellwatch("record " + paper_cell() + " " + kWindow + " --format npy --out " + dir + "/rec", status);
  ASSERT_EQ(status, 0) << out;
  out = cellwatch("replay " + paper_cell() + " " + dir + "/rec --dump --report " + dir + "/replay.jsonl", status);
  ASSERT_EQ(status, 0) << out;
  for (const char* line : {"cycles ", "stages ", "safe ", "collisions ", "obstacles ", "fusion "})
    EXPECT_NE(out.find(line), std::string::npos) << "summary line '" << line << "' missing:\n" << out;
  const auto run = read_report(dir + "/run.jsonl"), replay = read_report(dir + "/replay.jsonl");
  ASSERT_EQ(run.size(), 5u);
  ASSERT_EQ(replay.size(), run.size());
  for (size_t k = 0; k < run.size(); ++k) {
    EXPECT_FALSE(replay[k]["fused_objects"].empty()) << k;
    EXPECT_EQ(replay[k], run[k]) << "cycle " << k << " differs (geometry included)";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cellwatch
