// cellwatch serve CELL.yaml: the surveillance cycle on live input over DDS (ROS 2 wire-compatible,
// tools/ros_dds.h). Per sensor it subscribes to /NAME/depth/image_rect_raw (sensor_msgs/Image,
// 32FC1 or 16UC1) and /NAME/depth/camera_info (checked against the cell's calibration), and to
// /joint_states; it runs a cycle on every new frame set and publishes the report (std_msgs/String,
// the JSON line) on /cellwatch/report, the velocity scale (std_msgs/Float64) on
// /cellwatch/velocity_scale and the verdict (std_msgs/Bool) on /cellwatch/safe.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/engine.h"
#include "engine/report_json.h"
#include "engine/scenario.h"
#include "sensors/config_error.h"
#include "sensors/image_io.h"
#include "sensors/joint_log.h"
#include "sensors/number_text.h"
#include "tools/cycle_log.h"
#include "tools/recorded_input.h"
#include "tools/recording.h"
#include "tools/ros_dds.h"

namespace cellwatch::tools {

namespace {

struct ServeArgs {
  std::string cell;
  int domain = 0;
  int cycles = -1;
  double idle_s = 0;
  std::string report;
  bool dump = false;
  int threads = -1;
};

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// One sensor's latest frame as it arrived.
struct LiveFrame {
  DepthImage depth;
  double stamp = -INFINITY;  // s; -inf: nothing yet
  FrameStatus status = FrameStatus::missing;
  std::string problem;
};

// The frame in `m` for `sensor` into `f` (its status and problem say what is wrong with it).
void accept_image(const sensor_msgs_msg_dds__Image_& m, const Sensor& sensor, const std::string& topic, LiveFrame& f) {
  f.stamp = seconds(m.header_.stamp_);
  const std::string encoding = m.encoding_ ? m.encoding_ : "";
  const int bpp = encoding == "32FC1" ? 4 : encoding == "16UC1" ? 2 : 0;
  auto bad = [&](FrameStatus s, const std::string& why) {
    f.status = s;
    f.problem = "sensor " + sensor.name() + ": frame on " + topic + ": " + why;
  };
  if (bpp == 0) return bad(FrameStatus::unreadable, "encoding '" + encoding + "' (expected 32FC1 or 16UC1)");
  if (m.is_bigendian_) return bad(FrameStatus::unreadable, "big-endian data");
  if (static_cast<int>(m.width_) != sensor.width() || static_cast<int>(m.height_) != sensor.height())
    return bad(FrameStatus::wrong_size, "image is " + std::to_string(m.width_) + "x" + std::to_string(m.height_) +
                                            ", sensor '" + sensor.name() + "' is " + std::to_string(sensor.width()) +
                                            "x" + std::to_string(sensor.height()));
  if (m.step_ < m.width_ * static_cast<uint32_t>(bpp) ||
      m.data_._length < static_cast<uint64_t>(m.step_) * m.height_)
    return bad(FrameStatus::unreadable, "step " + std::to_string(m.step_) + " and " +
                                            std::to_string(m.data_._length) + " bytes do not hold the image");
  f.depth.resize(sensor.width(), sensor.height(), kInvalidDepth);
  for (int v = 0; v < sensor.height(); ++v) {
    const uint8_t* row = m.data_._buffer + static_cast<size_t>(v) * m.step_;
    float* out = f.depth.row(v);
    if (bpp == 4) {
      std::memcpy(out, row, static_cast<size_t>(sensor.width()) * 4);
    } else {
      for (int u = 0; u < sensor.width(); ++u) {
        uint16_t mm;
        std::memcpy(&mm, row + 2 * u, 2);
        out[u] = depth_metres(mm);
      }
    }
  }
  f.status = FrameStatus::ok;
  f.problem.clear();
}

// A camera_info that does not describe the cell's sensor is a configuration error.
void check_camera_info(const sensor_msgs_msg_dds__CameraInfo_& m, const Sensor& s, const std::string& topic) {
  const Intrinsics& k = s.intrinsics();
  const double expected[9] = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  bool same = static_cast<int>(m.width_) == s.width() && static_cast<int>(m.height_) == s.height();
  for (int i = 0; i < 9; ++i) same = same && std::fabs(m.k_[i] - expected[i]) <= 1e-6;
  if (same) return;
  std::string got = "[";
  for (int i = 0; i < 9; ++i) got += (i ? ", " : "") + number_text(m.k_[i]);
  throw ConfigError("sensor " + s.name() + ": camera_info on " + topic + " (" + std::to_string(m.width_) + "x" +
                    std::to_string(m.height_) + ", K " + got + "]) differs from the cell's calibration (" +
                    std::to_string(s.width()) + "x" + std::to_string(s.height()) + ", fx " + number_text(k.fx) +
                    ", fy " + number_text(k.fy) + ", cx " + number_text(k.cx) + ", cy " + number_text(k.cy) + ")");
}

void serve(const ServeArgs& a) {
  Scenario sc = load_scenario(a.cell);
  const std::unique_ptr<Engine> engine = make_engine(sc, a.cell, a.threads, a.dump);
  const std::span<const Sensor> sensors = engine->sensors();
  const size_t n = sensors.size();
  const double max_age = sc.engine.max_frame_age;

  RosNode node(a.domain);
  std::vector<dds_entity_t> image_readers, info_readers;
  for (const Sensor& s : sensors) {
    image_readers.push_back(node.reader(&sensor_msgs_msg_dds__Image__desc, depth_topic(s.name())));
    info_readers.push_back(node.reader(&sensor_msgs_msg_dds__CameraInfo__desc, camera_info_topic(s.name())));
  }
  const dds_entity_t joint_reader = sc.robot ? node.reader(&sensor_msgs_msg_dds__JointState__desc, kJointStatesTopic) : 0;
  const dds_entity_t report_writer = node.writer(&std_msgs_msg_dds__String__desc, "/cellwatch/report");
  const dds_entity_t scale_writer = node.writer(&std_msgs_msg_dds__Float64__desc, "/cellwatch/velocity_scale");
  const dds_entity_t safe_writer = node.writer(&std_msgs_msg_dds__Bool__desc, "/cellwatch/safe");

  CycleLog log({a.cycles > 0 ? a.cycles : 1500, false, sc.engine.fusion.max_clips, sc.engine.voxel_size, a.report,
                a.dump, "waiting", engine->sensors(), sc.robot ? sc.robot->model.get() : nullptr});
  std::printf("cellwatch serve %s on domain %d: %zu sensor%s", a.cell.c_str(), a.domain, n, n == 1 ? "" : "s");
  for (const Sensor& s : sensors) std::printf(" %s (%s)", s.name().c_str(), depth_topic(s.name()).c_str());
  std::printf(", robot %s%s\n", sc.robot ? sc.robot->model->name().c_str() : "none",
              sc.robot ? " (/joint_states; lookahead: the cell file's trajectory at the frames' times)" : "");
  std::fflush(stdout);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::vector<LiveFrame> live(n);
  std::vector<FrameStatus> status(n);
  std::vector<std::string> problem(n);
  std::vector<SensorFrame> frames(n);
  std::optional<JointLog> joints;
  std::vector<int> columns;
  std::vector<double> q(sc.robot ? static_cast<size_t>(sc.robot->model->dof()) : 0), values;
  JointConfigurations lookahead;
  std::string joint_problem;
  CycleReport explained;
  double last_cycle = -INFINITY, newest_seen = -INFINITY;
  std::vector<double> latency_ms;
  auto newest_arrival = Clock::now(), first_cycle = Clock::now();
  int cycles = 0;
  auto last_input = Clock::now();
  void* sample = nullptr;
  dds_sample_info_t info;

  while (!g_stop && (a.cycles < 0 || cycles < a.cycles)) {
    bool received = false;
    for (size_t i = 0; i < n; ++i) {
      sample = nullptr;
      while (dds_take(info_readers[i], &sample, &info, 1, 1) > 0) {
        if (info.valid_data)
          check_camera_info(*static_cast<sensor_msgs_msg_dds__CameraInfo_*>(sample), sensors[i],
                            camera_info_topic(sensors[i].name()));
        dds_return_loan(info_readers[i], &sample, 1);
        sample = nullptr;
      }
      while (dds_take(image_readers[i], &sample, &info, 1, 1) > 0) {
        if (info.valid_data) {
          accept_image(*static_cast<sensor_msgs_msg_dds__Image_*>(sample), sensors[i], depth_topic(sensors[i].name()),
                       live[i]);
          received = true;
        }
        dds_return_loan(image_readers[i], &sample, 1);
        sample = nullptr;
      }
    }
    while (sc.robot && dds_take(joint_reader, &sample, &info, 1, 1) > 0) {
      if (info.valid_data) {
        const auto& m = *static_cast<sensor_msgs_msg_dds__JointState_*>(sample);
        if (!joints) {
          // The first message names the joints; they are matched to the model by name.
          std::vector<std::string> names;
          for (uint32_t j = 0; j < m.name_._length; ++j) names.emplace_back(m.name_._buffer[j] ? m.name_._buffer[j] : "");
          joints.emplace(kJointStatesTopic, names);
          columns = joints->columns_for(robot_joint_names(*sc.robot->model));
        }
        values.assign(m.position_._buffer, m.position_._buffer + m.position_._length);
        joints->add(seconds(m.header_.stamp_), values);
      }
      dds_return_loan(joint_reader, &sample, 1);
      sample = nullptr;
    }
    if (received) last_input = Clock::now();
    if (a.idle_s > 0 && ms_between(last_input, Clock::now()) > 1000 * a.idle_s) break;

    // A new frame set: every sensor's latest frame has the newest time and the joint state has
    // caught up with it — or max_frame_age has passed (wall clock) since the newest frame came, and
    // whatever has not come is missing or stale (an unsafe cycle naming it).
    double newest = -INFINITY, oldest = INFINITY;
    for (const LiveFrame& f : live) {
      newest = std::max(newest, f.stamp);
      oldest = std::min(oldest, f.stamp);
    }
    if (newest > newest_seen) {
      newest_seen = newest;
      newest_arrival = Clock::now();
    }
    const double joint_time = joints && joints->sample_count() > 0 ? joints->time(joints->sample_count() - 1) : -INFINITY;
    const bool complete = oldest == newest && (!sc.robot || joint_time >= newest);
    const bool waited = ms_between(newest_arrival, Clock::now()) > 1000 * max_age;
    if (!(newest > last_cycle) || !(complete || waited)) {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      continue;
    }
    const double t = newest;
    last_cycle = t;
    const auto s0 = Clock::now();
    if (cycles == 0) first_cycle = s0;
    for (size_t i = 0; i < n; ++i) {
      status[i] = live[i].stamp == -INFINITY ? FrameStatus::missing : live[i].status;
      problem[i] = status[i] == FrameStatus::missing && live[i].problem.empty()
                       ? "sensor " + sensors[i].name() + ": no frame received on " + depth_topic(sensors[i].name())
                       : live[i].problem;
      frames[i] = status[i] == FrameStatus::ok ? SensorFrame{live[i].depth.pixels, live[i].stamp} : SensorFrame{};
    }
    CycleInput in{t, frames, {}, {}};
    joint_problem.clear();
    if (sc.robot) {
      if (!joints)
        joint_problem = "joint state: nothing received on " + std::string(kJointStatesTopic);
      else if (joint_state_at(*joints, columns, t, max_age, q, joint_problem))
        in.q_now = q;
      sc.robot->trajectory.lookahead(t, sc.robot->lookahead, lookahead);
      if (lookahead.count() > 0)
        in.lookahead = std::span<const double>(lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof()));
    }
    const auto s1 = Clock::now();
    const CycleReport& r = explain_input(engine->process(in), status, problem, joint_problem, explained);
    const auto s2 = Clock::now();
    const std::string line = to_json_line(r, a.dump);
    std_msgs_msg_dds__String_ text{const_cast<char*>(line.c_str())};
    dds_write(report_writer, &text);
    std_msgs_msg_dds__Float64_ scale{r.velocity_scale};
    dds_write(scale_writer, &scale);
    std_msgs_msg_dds__Bool_ safe{r.safe};
    dds_write(safe_writer, &safe);
    // From the newest frame's arrival to the published verdict (transport before arrival not included).
    latency_ms.push_back(ms_between(newest_arrival, Clock::now()));
    log.add(r, r.frame, t, ms_between(newest_arrival, s0), ms_between(s1, s2), TruthCheck{});
    ++cycles;
  }
  log.print_summary(cycles > 0 ? ms_between(first_cycle, Clock::now()) / 1000 : 0, stdout);
  if (!latency_ms.empty()) {
    std::sort(latency_ms.begin(), latency_ms.end());
    const auto at = [&](double f) { return latency_ms[std::min(latency_ms.size() - 1, static_cast<size_t>(f * static_cast<double>(latency_ms.size())))]; };
    std::printf("latency      newest frame received -> report published: median %.2f ms, p99 %.2f ms, max %.2f ms\n",
                at(0.5), at(0.99), latency_ms.back());
  }
  if (!a.report.empty()) std::printf("\nreport: %s (%d lines)\n", a.report.c_str(), cycles);
}

}  // namespace

void add_serve_command(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand(
      "serve",
      "Run the surveillance cycle on live depth images and joint states over DDS (ROS 2 wire-compatible): subscribes "
      "to /NAME/depth/image_rect_raw, /NAME/depth/camera_info per sensor and /joint_states; publishes "
      "/cellwatch/report (the JSON line), /cellwatch/velocity_scale and /cellwatch/safe.");
  cmd->add_option("cell", args->cell, "Cell YAML file (a scenario file: sensors, clip box, robot, engine)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--domain", args->domain, "DDS domain (ROS_DOMAIN_ID), default 0")->check(CLI::Range(0, 232));
  cmd->add_option("--cycles", args->cycles, "Stop after this many cycles (default: on SIGINT/SIGTERM)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--idle", args->idle_s, "Stop when no frame has arrived for this many seconds (default: never)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--report", args->report, "Also write the JSON Lines report here");
  cmd->add_flag("--dump", args->dump, "Add every fused object, known volume and safety zone to the report");
  cmd->add_option("--threads", args->threads, "Worker threads for the per-sensor stage (default: the cell's, 0 = all cores)");
  cmd->callback([args] { serve(*args); });
}

}  // namespace cellwatch::tools
