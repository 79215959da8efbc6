// `cellwatch record` and `cellwatch replay` end to end: a recording replays to `cellwatch run`'s
// reports on the same frames (exactly with npy, within the millimetre quantisation with png), and
// damaged recordings give unsafe cycles with reasons or configuration errors naming the files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "tests/support/property.h"
#include "tests/tools/recording_support.h"

namespace cellwatch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::paper_cell;
using testing::read_report;
using testing::read_text;
using testing::record;
using testing::replay;
using testing::temp_dir;
using testing::write_text;

std::string cellwatch(const std::string& args, int& status) { return testing::cellwatch_cli(args, status); }

// Frames 332-336 of the paper cell: the worker beside the robot (a collision, pseudo-objects, a
// distance of 16 mm), so the comparison sees more than an empty cell.
constexpr const char* kWindow = "--start 332 --frames 5";

void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// ---- An independent writer: the frame set's conventions written from their description alone
// (no cellwatch code): 16-bit big-endian greyscale PNG in millimetres with 0 = invalid (stored
// deflate blocks, CRC-32 and Adler-32 by hand), a ROS camera_info calibration, frames.yaml and
// joint_states.csv.

uint32_t crc32(const std::string& bytes) {
  uint32_t c = 0xFFFFFFFFu;
  for (const unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

std::string big_endian32(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

std::string png_chunk(const std::string& type, const std::string& data) {
  return big_endian32(static_cast<uint32_t>(data.size())) + type + data + big_endian32(crc32(type + data));
}

void write_png16(const std::string& path, int width, int height, const std::vector<uint16_t>& mm) {
  std::string raw;  // filter byte 0 per row, then the samples big-endian
  for (int v = 0; v < height; ++v) {
    raw += '\0';
    for (int u = 0; u < width; ++u) {
      const uint16_t x = mm[static_cast<size_t>(v * width + u)];
      raw += static_cast<char>(x >> 8);
      raw += static_cast<char>(x & 0xFF);
    }
  }
  std::string z = "\x78\x01";  // zlib stream of stored blocks
  for (size_t at = 0; at < raw.size(); at += 65535) {
    const size_t n = std::min<size_t>(65535, raw.size() - at);
    z += static_cast<char>(at + n == raw.size() ? 1 : 0);
    z += {static_cast<char>(n & 0xFF), static_cast<char>(n >> 8), static_cast<char>(~n & 0xFF), static_cast<char>((~n >> 8) & 0xFF)};
    z += raw.substr(at, n);
  }
  uint32_t a = 1, b = 0;
  for (const unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  z += big_endian32((b << 16) | a);
  const std::string header = big_endian32(static_cast<uint32_t>(width)) + big_endian32(static_cast<uint32_t>(height)) +
                             std::string{16, 0, 0, 0, 0};  // bit depth 16, greyscale, deflate, no filter, no interlace
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      << "\x89PNG\r\n\x1a\n" << png_chunk("IHDR", header) << png_chunk("IDAT", z) << png_chunk("IEND", "");
}

// One planar camera 3 m above the floor looking straight down at a 0.6 x 0.4 x 0.5 m crate, the
// robot beside the view: depth is 2.5 m on the crate's top, 3 m on the floor, nothing else.
constexpr int kWidth = 64, kHeight = 48;
constexpr double kF = 80, kCx = 31.5, kCy = 23.5;

std::vector<uint16_t> crate_depth_mm() {
  std::vector<uint16_t> mm;
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      // The ray through pixel (u, v) meets the top (z_S = 2.5) inside the crate or the floor.
      const double x = 2.5 * (u - kCx) / kF, y = 2.5 * (v - kCy) / kF;
      mm.push_back(std::fabs(x) < 0.3 && std::fabs(y) < 0.2 ? 2500 : 3000);
    }
  return mm;
}

const char* kCrateCell = R"(cell:
  clip_box: {min: [-1.5, -1.5, 0.05], max: [2.5, 1.5, 2.5]}
sensors:
  - name: top
    resolution: [64, 48]
    intrinsics: {fx: 80, fy: 80, cx: 31.5, cy: 23.5}
    depth: planar
    range: [0.2, 6]
    pose: {matrix: [[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 3], [0, 0, 0, 1]]}
objects:
  - {name: floor, box: {center: [0, 0, -0.05], size: [8, 8, 0.1]}}
  - {name: crate, box: {center: [0, 0, 0.25], size: [0.6, 0.4, 0.5]}}
robot:
  model: builtin:rx130
  base: {position: [2.0, 0, 0]}
  trajectory: [{t: 0, q: [0, 0, 0, 0, 0, 0]}, {t: 1, q: [0.3, 0, 0, 0, 0, 0]}]
  lookahead: {count: 2, dt: 0.1}
run: {frames: 2, rate_hz: 10}
)";


TEST(ReplayCommand, AFrameSetFromAnIndependentWriterReplaysLikeTheSimulation) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  write_text(dir + "/cell.yaml", kCrateCell);
  fs::create_directories(rec + "/top");
  // ROS camera_info names; the pose as position + rpy (the cell file has the matrix).
  write_text(rec + "/top.yaml", R"(image_width: 64
image_height: 48
camera_name: top
camera_matrix: {rows: 3, cols: 3, data: [80, 0, 31.5, 0, 80, 23.5, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
projection_matrix: {rows: 3, cols: 4, data: [80, 0, 31.5, 0, 0, 80, 23.5, 0, 0, 0, 1, 0]}
depth: planar
range: [0.2, 6]
pose: {position: [0, 0, 3], rpy: [3.141592653589793, 0, 0]}
)");
  write_text(rec + "/frames.yaml",
             "format: cellwatch-frames-1\nsensors: [top]\nframes:\n  - {frame: 0, time: 0}\n  - {frame: 1, time: 0.1}\n");
  std::vector<uint16_t> mm = crate_depth_mm();
  write_png16(rec + "/top/000000.png", kWidth, kHeight, mm);
  // Frame 1: a 3x3 dropout (0 = invalid) where the floor is seen: unknown, so occupied.
  for (int v = 5; v < 8; ++v)
    for (int u = 5; u < 8; ++u) mm[static_cast<size_t>(v * kWidth + u)] = 0;
  write_png16(rec + "/top/000001.png", kWidth, kHeight, mm);
  write_text(rec + "/joint_states.csv",
             "time,joint_1,joint_2,joint_3,joint_4,joint_5,joint_6\n0,0,0,0,0,0,0\n1,0.3,0,0,0,0,0\n");

  int status = 0;
  const std::string ran =
      cellwatch("run " + dir + "/cell.yaml --no-noise --no-ground-truth --report " + dir + "/run.jsonl", status);
  ASSERT_EQ(status, 0) << ran;
  const std::string out = cellwatch("replay " + dir + "/cell.yaml " + rec + " --report " + dir + "/replay.jsonl", status);
  ASSERT_EQ(status, 0) << out;
  const auto run = read_report(dir + "/run.jsonl"), r = read_report(dir + "/replay.jsonl");
  ASSERT_EQ(run.size(), 2u);
  ASSERT_EQ(r.size(), 2u);
  // Frame 0 is the simulated frame within the millimetre rounding.
  EXPECT_EQ(run[0]["counts"]["segments"], json::array({1})) << "the simulation sees the crate";
  for (const char* key : {"safe", "reason_code", "collision", "closest"}) EXPECT_EQ(r[0][key], run[0][key]) << key;
  EXPECT_EQ(r[0]["counts"], run[0]["counts"]);
  ASSERT_TRUE(run[0]["min_distance"].is_number());
  EXPECT_NEAR(r[0]["min_distance"].get<double>(), run[0]["min_distance"].get<double>(), 0.5e-3);
  // Frame 1: the dropout is one more obstacle, its rays occupied through the box.
  EXPECT_EQ(r[1]["counts"]["segments"][0].get<int>(), run[1]["counts"]["segments"][0].get<int>() + 1);
  EXPECT_GE(r[1]["counts"]["hidden_pixels"][0].get<int>(), run[1]["counts"]["hidden_pixels"][0].get<int>() + 9);
  fs::remove_all(dir);
}

// Offline the future is known: lookahead from the joint log's later samples equals the
// trajectory's wherever the log covers it (the crate cell's robot moves linearly for 1 s).
TEST(ReplayCommand, LookaheadFromTheLogMatchesTheTrajectoryItRecorded) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  std::string cell = kCrateCell;
  replace_once(cell, "run: {frames: 2, rate_hz: 10}", "run: {frames: 6, rate_hz: 10}");
  write_text(dir + "/cell.yaml", cell);
  int status = 0;
  std::string out = cellwatch("record " + dir + "/cell.yaml --format npy --no-noise --out " + rec, status);
  ASSERT_EQ(status, 0) << out;
  const std::string base = "replay " + dir + "/cell.yaml " + rec + " --dump --report ";
  out = cellwatch(base + dir + "/trajectory.jsonl", status);
  ASSERT_EQ(status, 0) << out;
  out = cellwatch(base + dir + "/log.jsonl --lookahead log", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("lookahead from the joint log"), std::string::npos) << out;
  const auto trajectory = read_report(dir + "/trajectory.jsonl"), log = read_report(dir + "/log.jsonl");
  ASSERT_EQ(trajectory.size(), 6u);
  ASSERT_EQ(log.size(), 6u);
  // Cycles 0-3: t + 2 x 0.1 s lies within the log (samples at 0 .. 0.5 s).
  for (size_t k = 0; k < 4; ++k) {
    ASSERT_EQ(log[k]["safety_zones"].size(), trajectory[k]["safety_zones"].size()) << k;
    for (size_t z = 0; z < log[k]["safety_zones"].size(); ++z) {
      const auto& a = log[k]["safety_zones"][z]["vertices"];
      const auto& b = trajectory[k]["safety_zones"][z]["vertices"];
      ASSERT_EQ(a.size(), b.size()) << k << " zone " << z;
      for (size_t v = 0; v < a.size(); ++v)
        for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(a[v][i].get<double>(), b[v][i].get<double>(), 1e-9) << k << " zone " << z;
    }
    EXPECT_NEAR(log[k]["min_distance"].get<double>(), trajectory[k]["min_distance"].get<double>(), 1e-9) << k;
  }
  // The last cycle looks beyond the log's end: the log's last sample is held, the trajectory goes on.
  EXPECT_NE(log[5]["min_distance"], trajectory[5]["min_distance"]);
  fs::remove_all(dir);
}

TEST(ReplayCommand, NpyRecordingReplaysToTheRunsReportsExactly) {
  const std::string dir = temp_dir();
  int status = 0;
  const std::string ran = cellwatch("run " + paper_cell() + " " + kWindow + " --dump --report " + dir + "/run.jsonl", status);
  ASSERT_EQ(status, 0) << ran;
  record(std::string(kWindow) + " --format npy", dir + "/rec");
  std::string out;
  const auto replayed = replay(dir + "/rec", "--dump", &out);
  // The same summary, line by line, but for the timings.
  for (const char* line : {"safe ", "collisions ", "min distance", "speed ", "obstacles ", "fusion ", "voxels ", "pseudo ",
                           "soundness "}) {
    const auto pick = [&](const std::string& text) {
      const size_t at = text.find(std::string("\n") + line);
      return at == std::string::npos ? std::string("(none)") : text.substr(at, text.find('\n', at + 1) - at);
    };
    EXPECT_EQ(pick(out), pick(ran)) << out;
  }
  const auto run = read_report(dir + "/run.jsonl");
  ASSERT_EQ(run.size(), 5u);
  ASSERT_EQ(replayed.size(), run.size());
  int unsafe = 0;
  for (size_t k = 0; k < run.size(); ++k) {
    EXPECT_FALSE(replayed[k]["fused_objects"].empty()) << k;
    EXPECT_TRUE(replayed[k].contains("pseudo_objects")) << "the recorded ground truth is used";
    EXPECT_EQ(replayed[k], run[k]) << "cycle " << k << " differs (geometry and ground truth included)";
    unsafe += !run[k]["safe"].get<bool>();
  }
  EXPECT_GT(unsafe, 0) << "the window should hold a collision";
  // Without ground truth the report lacks exactly its keys.
  const auto plain = replay(dir + "/rec", "--no-ground-truth");
  ASSERT_EQ(plain.size(), run.size());
  json expected = run[1];
  expected.erase("pseudo_objects");
  expected.erase("robot_adjacent");
  expected.erase("true_distance");
  expected.erase("stop_cause");  // decided with ground truth where there is some (a true object, a pseudo-object)
  for (const char* key : {"fused_objects", "known_volumes", "safety_zones", "closest_points", "cell"}) expected.erase(key);
  for (const char* key : {"collision", "closest"})  // what the explained object holds, by ground truth
    if (expected[key].is_object() && expected[key].contains("explain")) expected[key]["explain"].erase("truth");
  expected["counts"]["known"] = 0;  // known volumes are counted only when dumped
  json plain_line = plain[1];
  plain_line.erase("stop_cause");
  EXPECT_EQ(plain_line, expected);
  fs::remove_all(dir);
}

// PNG stores whole millimetres: the verdicts stay, the geometry moves by the rounding.
TEST(ReplayCommand, PngRecordingReplaysWithinTheMillimetreQuantisation) {
  const std::string dir = temp_dir();
  int status = 0;
  const std::string ran = cellwatch("run " + paper_cell() + " " + kWindow + " --report " + dir + "/run.jsonl", status);
  ASSERT_EQ(status, 0) << ran;
  record(kWindow, dir + "/rec");
  EXPECT_TRUE(fs::exists(dir + "/rec/cam0/000332.png"));
  const auto replayed = replay(dir + "/rec");
  const auto run = read_report(dir + "/run.jsonl");
  ASSERT_EQ(replayed.size(), run.size());
  // What the collision is (zone, link, configuration) and what explains it (per sensor, the kind of
  // segment, the ground truth) stay; the fused object's and segments' numbers may move with the
  // segments (flying-pixel decisions compare depths, and rounding to millimetres makes ties).
  const auto verdict = [](json c) {
    if (!c.is_object()) return c;
    c.erase("object");
    if (c.contains("explain"))
      for (json& seg : c["explain"]["segments"]) seg = json{{"sensor", seg["sensor"]}, {"kind", seg["kind"]}};
    return c;
  };
  for (size_t k = 0; k < run.size(); ++k) {
    for (const char* key : {"safe", "reason_code"}) EXPECT_EQ(replayed[k][key], run[k][key]) << k << " " << key;
    EXPECT_EQ(verdict(replayed[k]["collision"]), verdict(run[k]["collision"])) << k;
    ASSERT_EQ(replayed[k]["min_distance"].is_null(), run[k]["min_distance"].is_null()) << k;
    if (!run[k]["min_distance"].is_null()) {
      EXPECT_NEAR(replayed[k]["min_distance"].get<double>(), run[k]["min_distance"].get<double>(), 0.5e-3) << k;
    }
    for (size_t s = 0; s < 2; ++s)
      EXPECT_LE(std::abs(replayed[k]["counts"]["segments"][s].get<int>() - run[k]["counts"]["segments"][s].get<int>()), 3)
          << k;
  }
  fs::remove_all(dir);
}

TEST(ReplayCommand, DamagedFilesMakeTheirCyclesUnsafeNamingTheFile) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  record("--frames 5 --format npy --no-ground-truth", rec);
  const auto intact = replay(rec);
  ASSERT_EQ(intact.size(), 5u);
  fs::remove(rec + "/cam0/000001.npy");
  write_text(rec + "/cam1/000002.npy", "garbage");
  {
    std::ifstream small(rec + "/cam0/000000.npy", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(small)), std::istreambuf_iterator<char>());
    std::ofstream(rec + "/cam0/000003.npy", std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  }
  testing::write_4x4_npy(rec + "/cam1/000004.npy");  // valid .npy, wrong size
  const auto r = replay(rec);
  ASSERT_EQ(r.size(), 5u) << "no cycle is skipped";
  EXPECT_EQ(r[0], intact[0]);
  EXPECT_EQ(r[4]["reason_code"], "frame_size");
  EXPECT_EQ(r[4]["reason"], "sensor cam1: " + rec + "/cam1/000004.npy: image is 4x4, sensor 'cam1' is 160x120");
  EXPECT_EQ(r[1]["safe"], false);
  EXPECT_EQ(r[1]["reason_code"], "frame_missing");
  EXPECT_EQ(r[1]["reason"], "sensor cam0: " + rec + "/cam0/000001.npy: missing");
  EXPECT_EQ(r[2]["reason_code"], "frame_missing");
  EXPECT_EQ(r[2]["reason"], "sensor cam1: " + rec + "/cam1/000002.npy: not a version 1 .npy file");
  EXPECT_EQ(r[3]["reason"], "sensor cam0: " + rec + "/cam0/000003.npy: truncated .npy data");
  for (int k = 1; k <= 4; ++k) EXPECT_EQ(r[static_cast<size_t>(k)]["velocity_scale"], 0.0) << k;
  fs::remove_all(dir);
}

TEST(ReplayCommand, SensorsNeedNotShareTimesAndStaleFramesAreUnsafe) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  record("--frames 6 --format npy --no-ground-truth", rec);
  const auto intact = replay(rec);
  ASSERT_EQ(intact.size(), 6u);
  // cam1 delivers frame 0 only, then again from frame 4: at 15 Hz frame 1 is 67 ms after its
  // frame (within max_frame_age 0.1 s), frames 2 and 3 are stale.
  testing::only_sensor_in_frames(rec, "cam0", 1, 3);
  const auto r = replay(rec);
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0], intact[0]);
  EXPECT_EQ(r[1]["reason_code"], "none") << r[1]["reason"];
  EXPECT_EQ(r[1]["counts"]["segments"][0], intact[1]["counts"]["segments"][0]);
  for (size_t k : {2u, 3u}) {
    EXPECT_EQ(r[k]["safe"], false);
    EXPECT_EQ(r[k]["reason_code"], "frame_stale");
    EXPECT_NE(r[k]["reason"].get<std::string>().find("sensor cam1: frame time 0 s is more than 0.1 s"), std::string::npos)
        << r[k]["reason"];
  }
  EXPECT_EQ(r[4]["reason_code"], intact[4]["reason_code"]);
  EXPECT_EQ(r[4]["counts"], intact[4]["counts"]);
  // With --rate the cycles fall between frames too: each takes every sensor's latest frame before
  // it (and the robot between its samples); at a frame's time it is that frame's cycle.
  const auto between = replay(rec, "--rate 30");
  ASSERT_EQ(between.size(), 11u);
  EXPECT_NEAR(between[1]["time"].get<double>(), 1 / 30.0, 1e-12);
  EXPECT_EQ(between[1]["reason_code"], "none") << between[1]["reason"];
  EXPECT_EQ(between[2]["counts"], r[1]["counts"]);
  EXPECT_EQ(between[4]["reason_code"], "frame_stale");
  fs::remove_all(dir);
}

TEST(ReplayCommand, JointStatesComeFromTheLogByName) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  record("--frames 4 --format npy --no-ground-truth", rec);
  const auto intact = replay(rec);
  ASSERT_EQ(intact.size(), 4u);
  // Columns in another order, an extra joint: the same cycles.
  std::string csv = read_text(rec + "/joint_states.csv");
  std::istringstream lines(csv);
  std::string line, swapped;
  while (std::getline(lines, line)) {
    if (line[0] == '#') continue;
    std::vector<std::string> c;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) c.push_back(cell);
    ASSERT_EQ(c.size(), 7u);
    std::swap(c[1], c[6]);
    for (size_t i = 0; i < c.size(); ++i) swapped += c[i] + ",";
    swapped += (c[0] == "time" ? "gripper" : "0.01");
    swapped += "\n";
  }
  write_text(rec + "/joint_states.csv", swapped);
  EXPECT_EQ(replay(rec), intact);
  // The log ends after frame 1: frame 2 is 67 ms after it (held), frame 3 stale.
  std::string two;
  std::istringstream again(swapped);
  for (int k = 0; k < 3 && std::getline(again, line); ++k) two += line + "\n";
  write_text(rec + "/joint_states.csv", two);
  const auto r = replay(rec);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[1], intact[1]);
  EXPECT_EQ(r[2]["reason_code"], intact[2]["reason_code"]);
  EXPECT_EQ(r[3]["safe"], false);
  EXPECT_EQ(r[3]["reason_code"], "joint_state");
  EXPECT_EQ(r[3]["reason"], "joint state: latest sample at 0.06666666667 s is more than 0.1 s before the cycle time 0.2");
  // A missing joint is a configuration error naming the file and the joint.
  replace_once(two, "joint_2", "joint_x");
  write_text(rec + "/joint_states.csv", two);
  int status = 0;
  const std::string out = cellwatch("replay " + paper_cell() + " " + rec, status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find(rec + "/joint_states.csv: no column for the robot's joint 'joint_2'"), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST(ReplayCommand, CalibrationMismatchIsAConfigurationErrorNamingBoth) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  record("--frames 1 --no-ground-truth", rec);
  int status = 0;
  std::string calibration = read_text(rec + "/cam1.yaml");
  const std::string original = calibration;
  replace_once(calibration, "image_width: 160", "image_width: 161");
  write_text(rec + "/cam1.yaml", calibration);
  std::string out = cellwatch("replay " + paper_cell() + " " + rec, status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find(rec + "/cam1.yaml: calibration of sensor 'cam1' does not match " + paper_cell() +
                     " sensors[1]: image_width 161 (recorded) vs 160 (cell)"),
            std::string::npos)
      << out;
  write_text(rec + "/cam1.yaml", original);
  std::string index = read_text(rec + "/frames.yaml");
  replace_once(index, "sensors: [cam0, cam1]", "sensors: [cam0]");
  write_text(rec + "/frames.yaml", index);
  out = cellwatch("replay " + paper_cell() + " " + rec, status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find(paper_cell() + ": sensors[1] 'cam1' is not in the recording " + rec + "/frames.yaml (sensors: cam0)"),
            std::string::npos)
      << out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cellwatch
