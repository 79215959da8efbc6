// `cellwatch serve` with `cellwatch publish` as separate processes over DDS, loopback only (a
// Cyclone configuration of its own, a domain per test run): the served reports are the offline
// replay's of the same frames; a sensor that falls silent makes cycles unsafe (stale, naming it)
// and safe again when it is back; a wrongly sized frame is an unsafe cycle; a camera_info that
// differs from the cell's calibration is an error naming the sensor.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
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

// Loopback only, no multicast: the test's processes find each other and nothing else. Set in
// this process's environment, so that every cellwatch it starts inherits it.
void use_loopback(const std::string& dir) {
  const std::string path = dir + "/cyclonedds.xml";
  std::ofstream(path) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
    <Internal><SocketReceiveBufferSize min="default" max="8MiB"/></Internal>
  </Domain>
</CycloneDDS>
)";
  ::setenv("CYCLONEDDS_URI", ("file://" + path).c_str(), 1);
}

// A domain of this test process's own. ctest runs the tests as parallel processes, and two on one
// domain hear each other's frames: `pid % 200` once gave two the same domain in CI, and one served
// the other's recording. The first id (of 1..232) whose lock file this process can lock is its
// own; the descriptor stays open, so the lock lasts as long as the process and no longer.
std::string domain() {
  static const std::string own = [] {
    for (int id = 1; id <= 232; ++id) {
      const fs::path lock = fs::temp_directory_path() / ("cellwatch_test_dds_domain_" + std::to_string(id) + ".lock");
      const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return std::to_string(id);
      ::close(fd);
    }
    ADD_FAILURE() << "no DDS domain of 1..232 is free: every lock file in " << fs::temp_directory_path() << " is held";
    return std::string("0");
  }();
  return own;
}

// serve in the background (at most `cycles` cycles, leaving when idle for 30 s) while publish
// streams the recording slower than real time, so that the serving cycle keeps up with every frame
// on a loaded machine (serve takes the newest frames: a cycle that falls behind skips frames).
// Returns serve's output.
// Nodes and recordings are published slower than real time, so that a loaded machine's cycle keeps
// up with every frame; a Debug (sanitizer) build's cycle takes up to seconds.
#ifdef NDEBUG
constexpr double kNodeSpeed = 0.25, kNodeLead = 5;
#else
constexpr double kNodeSpeed = 0.02, kNodeLead = 15;
#endif
std::string serve_while_publishing(const std::string& dir, const std::string& rec, int cycles, int& serve_status,
                                   const std::string& publish_args = "", const std::string& serve_args = "",
                                   const std::string& speed = std::to_string(kNodeSpeed)) {
  use_loopback(dir);
  const std::string serve = "timeout 120 " + std::string(CELLWATCH_BINARY) + " serve " + paper_cell() + " --domain " +
                            domain() + " --cycles " + std::to_string(cycles) + " --idle 30 --report " + dir +
                            "/serve.jsonl " + serve_args + " > " + dir + "/serve.txt 2>&1";
  FILE* server = popen(serve.c_str(), "r");
  int status = 0;
  const std::string published =
      testing::cellwatch_cli("publish " + rec + " --domain " + domain() + " --speed " + speed + " " + publish_args, status);
  serve_status = server ? pclose(server) : -1;
  return read_text(dir + "/serve.txt") + "\n--- publish:\n" + published;
}

// What a served cycle must share with the replayed one: everything but the timings, the time (the
// message stamps keep nanoseconds) and the velocity scales, whose rise limit sees those times.
void expect_same_cycle(const json& served, const json& replayed, size_t k) {
  EXPECT_NEAR(served["time"].get<double>(), replayed["time"].get<double>(), 1e-9) << k;
  for (const char* key : {"safe", "reason_code", "collision", "closest", "counts", "fusion", "voxels"})
    EXPECT_EQ(served[key], replayed[key]) << "cycle " << k << " " << key;
  ASSERT_EQ(served["min_distance"].is_null(), replayed["min_distance"].is_null()) << k;
  if (!replayed["min_distance"].is_null()) {
    EXPECT_NEAR(served["min_distance"].get<double>(), replayed["min_distance"].get<double>(), 1e-6) << k;
  }
}

// cam1 sent frame 0, was silent for frames 1-3 and is back from frame 4: frame 1 (67 ms after its
// last frame) is within max_frame_age, frames 2 and 3 are stale naming it, frame 4 is not.
void expect_cam1_silent_for_frames_1_to_3(const std::vector<json>& r, const std::string& out) {
  ASSERT_GE(r.size(), 5u) << out;
  EXPECT_EQ(r[0]["reason_code"], "none") << r[0]["reason"];
  EXPECT_EQ(r[1]["reason_code"], "none") << "67 ms old is within max_frame_age: " << r[1]["reason"];
  for (size_t k : {2u, 3u}) {
    EXPECT_EQ(r[k]["safe"], false) << k;
    EXPECT_EQ(r[k]["reason_code"], "frame_stale") << k << " " << out;
    EXPECT_NE(r[k]["reason"].get<std::string>().find("sensor cam1: frame time 0 s"), std::string::npos) << r[k]["reason"];
  }
  EXPECT_EQ(r[4]["reason_code"], "none") << "cam1 is back: " << r[4]["reason"];
}


// The paper's master-slave cell as separate processes: serve, one node per camera and one for the
// joint states, each `publish SCENARIO ...` with its own frames; all keep step through --at.
struct Node {
  std::string args;  // "--sensor cam0 --start 332 --frames 5"
  double delay = 0;  // s of cell time after the first frame: a node started later
};
std::string serve_with_nodes(const std::string& dir, const std::vector<Node>& nodes, int cycles,
                             int& serve_status) {
  use_loopback(dir);
  const std::string serve = "timeout 120 " + std::string(CELLWATCH_BINARY) + " serve " + paper_cell() + " --domain " +
                            domain() + " --cycles " + std::to_string(cycles) + " --idle 30 --report " + dir +
                            "/serve.jsonl > " + dir + "/serve.txt 2>&1";
  FILE* server = popen(serve.c_str(), "r");
  const double at = static_cast<double>(std::time(nullptr)) + kNodeLead;
  std::string all = "(";
  for (size_t i = 0; i < nodes.size(); ++i) {
    char when[64];
    std::snprintf(when, sizeof when, "%.3f", at + nodes[i].delay / kNodeSpeed);
    all += " timeout 120 " + std::string(CELLWATCH_BINARY) + " publish " + paper_cell() + " " + nodes[i].args +
           " --domain " + domain() + " --speed " + std::to_string(kNodeSpeed) + " --at " + when + " > " + dir +
           "/node" + std::to_string(i) + ".txt 2>&1 &";
  }
  all += " wait)";
  const int published = std::system(all.c_str());
  serve_status = server ? pclose(server) : -1;
  std::string out = read_text(dir + "/serve.txt") + "\n--- nodes (" + std::to_string(published) + "):\n";
  for (size_t i = 0; i < nodes.size(); ++i) out += read_text(dir + "/node" + std::to_string(i) + ".txt");
  return out;
}

// The served report (dir/serve.jsonl) is, cycle by cycle, the replay's: every served cycle is the
// replayed cycle of its time. A cycle that falls behind on a heavily loaded machine skips a frame
// set (serve takes the newest frames, as a live cell must), so the count is bounded, not fixed:
// the last frame set is always served (nothing newer replaces it), and most of the others.
void expect_served_as_replayed(const std::string& dir, const std::vector<json>& replayed, const std::string& out) {
  const auto served = read_report(dir + "/serve.jsonl");
  ASSERT_LE(served.size(), replayed.size()) << out;
  ASSERT_GE(2 * served.size(), replayed.size()) << out;
  size_t j = 0;
  for (size_t k = 0; k < served.size(); ++k) {
    const double t = served[k]["time"].get<double>();
    while (j < replayed.size() && replayed[j]["time"].get<double>() < t - 1e-6) ++j;
    ASSERT_LT(j, replayed.size()) << "served cycle " << k << " at t = " << t << " s is no replayed cycle\n" << out;
    expect_same_cycle(served[k], replayed[j], k);
    ++j;
  }
  EXPECT_EQ(j, replayed.size()) << "the last frame set was not served\n" << out;
}

TEST(ServeCommand, SensorNodesAndAJointNodeServeTheReplaysReports) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  record("--start 332 --frames 5 --format npy --no-ground-truth", rec);
  const auto replayed = replay(rec);
  ASSERT_EQ(replayed.size(), 5u);
  int status = 0;
  const std::string frames = " --start 332 --frames 5";
  const std::string out =
      serve_with_nodes(dir, {{"--sensor cam0" + frames}, {"--sensor cam1" + frames}, {"--joints" + frames}}, 5, status);
  ASSERT_EQ(status, 0) << out;
  expect_served_as_replayed(dir, replayed, out);
  fs::remove_all(dir);
}

TEST(ServeCommand, KillingASensorNodeMakesCyclesStaleAndRestartingItSafe) {
  const std::string dir = temp_dir();
  int status = 0;
  // cam1's node sends frame 0 and stops; a new cam1 node sends from frame 4 on.
  const std::string out = serve_with_nodes(dir,
                                           {{"--sensor cam0 --frames 6"},
                                            {"--joints --frames 6"},
                                            {"--sensor cam1 --frames 1"},
                                            {"--sensor cam1 --start 4 --frames 2", 4 / 15.0}},
                                           6, status);
  ASSERT_EQ(status, 0) << out;
  const auto r = read_report(dir + "/serve.jsonl");
  ASSERT_EQ(r.size(), 6u) << out;
  expect_cam1_silent_for_frames_1_to_3(r, out);
  EXPECT_EQ(r[5]["reason_code"], "none") << r[5]["reason"];
  fs::remove_all(dir);
}

TEST(ServeCommand, ServedReportsAreTheReplaysOfTheSameFrames) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  record("--start 332 --frames 5 --format npy --no-ground-truth", rec);
  const auto replayed = replay(rec);
  ASSERT_EQ(replayed.size(), 5u);
  int status = 0;
  const std::string out = serve_while_publishing(dir, rec, 5, status);
  ASSERT_EQ(status, 0) << out;
  expect_served_as_replayed(dir, replayed, out);
  fs::remove_all(dir);
}

// 16UC1 (millimetres, RealSense's Z16) is the PNG recording's convention: a served 16UC1 stream of
// a frame set is the replay of the same frames recorded as PNG.
TEST(ServeCommand, MillimetreImagesServeThePngReplaysReports) {
  const std::string dir = temp_dir(), rec = dir + "/rec", png = dir + "/png";
  record("--start 332 --frames 5 --format npy --no-ground-truth", rec);
  record("--start 332 --frames 5 --no-ground-truth", png);
  const auto replayed = replay(png);
  ASSERT_EQ(replayed.size(), 5u);
  int status = 0;
  const std::string out = serve_while_publishing(dir, rec, 5, status, "--encoding 16UC1");
  ASSERT_EQ(status, 0) << out;
  expect_served_as_replayed(dir, replayed, out);
  fs::remove_all(dir);
}

TEST(ServeCommand, ASilentSensorMakesCyclesStaleAndItsReturnSafe) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  record("--frames 6 --format npy --no-ground-truth", rec);
  // cam1 sends frame 0, is silent for frames 1-3 (its node down), and is back from frame 4.
  testing::only_sensor_in_frames(rec, "cam0", 1, 3);
  testing::write_4x4_npy(rec + "/cam0/000005.npy");  // a wrongly sized frame of cam0
  int status = 0;
  // While cam1 is silent, serve waits max_frame_age (0.1 s wall) after cam0's frame before it
  // cycles; a publisher delayed by load catches up on its schedule, and a next frame inside that
  // wait supersedes the one waited for (5 of 6 cycles, once under ctest -j2). At speed 0.1 the
  // frames come 0.67 s apart in Release, not 0.27 s (Debug's are 1.7 s apart already).
  const std::string out = serve_while_publishing(dir, rec, 6, status, "", "", std::to_string(std::min(kNodeSpeed, 0.1)));
  ASSERT_EQ(status, 0) << out;
  const auto r = read_report(dir + "/serve.jsonl");
  ASSERT_EQ(r.size(), 6u) << out;
  expect_cam1_silent_for_frames_1_to_3(r, out);
  EXPECT_EQ(r[5]["reason_code"], "frame_size");
  EXPECT_EQ(r[5]["reason"], "sensor cam0: frame on /cam0/depth/image_rect_raw: image is 4x4, sensor 'cam0' is 160x120");
  fs::remove_all(dir);
}

// At a fixed rate the cycles go on when the cameras stop, and turn stale: a cycle every 0.1 s of
// the frames' clock (which runs on with the wall clock), fresh while frames come in real time.
TEST(ServeCommand, AFixedRateCyclesOnAndGoesStaleWhenTheCamerasStop) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  record("--frames 3 --format npy --no-ground-truth", rec);
  int status = 0;
  const std::string out = serve_while_publishing(dir, rec, 8, status, "", "--rate 10", "1");
  ASSERT_EQ(status, 0) << out;
  const auto r = read_report(dir + "/serve.jsonl");
  ASSERT_EQ(r.size(), 8u) << out;
  EXPECT_NE(r[0]["reason_code"], "frame_stale") << r[0]["reason"];
  // On the ticks of the period from the first cycle (a cycle that overran delays the next; it
  // does not move the ticks after it), later only when a frame less delayed than all before moved
  // the frames' clock on.
  for (size_t k = 1; k < r.size(); ++k) {
    EXPECT_GT(r[k]["time"].get<double>(), r[k - 1]["time"].get<double>()) << k << " " << out;
    EXPECT_GE(r[k]["time"].get<double>() - r[0]["time"].get<double>(), 0.1 * static_cast<double>(k) - 5e-3)
        << k << " " << out;
  }
  // The last frame and joint state are at 0.133 s; 8 cycles reach 0.8 s at the least: stale.
  EXPECT_EQ(r.back()["safe"], false);
  EXPECT_NE(r.back()["reason"].get<std::string>().find("is more than 0.1 s before the cycle time"), std::string::npos)
      << r.back()["reason"];
  fs::remove_all(dir);
}

TEST(ServeCommand, ACameraInfoOtherThanTheCellsCalibrationIsAnErrorNamingTheSensor) {
  const std::string dir = temp_dir(), rec = dir + "/rec";
  record("--frames 2 --format npy --no-ground-truth", rec);
  std::string calibration = read_text(rec + "/cam1.yaml");
  const size_t at = calibration.find("data: [");
  ASSERT_NE(at, std::string::npos);
  calibration.replace(at, 7, "data: [300, 0, 79.5, 0, 300, 59.5, 0, 0, 1]\n  # was: [");
  testing::write_text(rec + "/cam1.yaml", calibration);
  int status = 0;
  const std::string out = serve_while_publishing(dir, rec, 2, status);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("sensor cam1: camera_info on /cam1/depth/camera_info (160x120, K [300, 0, 79.5"), std::string::npos)
      << out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cellwatch
