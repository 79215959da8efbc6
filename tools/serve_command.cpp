// cellwatch serve CELL.yaml: the surveillance cycle on live input over DDS (ROS 2 wire-compatible,
// tools/ros_dds.h; input in tools/live_input.h). Per sensor it subscribes to its depth images
// (sensor_msgs/Image, 32FC1 or 16UC1) and camera_info (checked against the cell's calibration),
// and to the joint states, on the cell file's `live` topics (defaults /NAME/depth/image_rect_raw,
// /NAME/depth/camera_info, /joint_states); it runs a cycle on every new frame set or at a fixed
// rate, and publishes the report (std_msgs/String, the JSON line), the velocity scale
// (std_msgs/Float64) and the verdict (std_msgs/Bool) under the `live.reports` prefix (/cellwatch).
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
#include "tools/command_line.h"
#include "tools/report_options.h"
#include "tools/cycle_log.h"
#include "tools/recorded_input.h"
#include "tools/recording.h"
#include "tools/live_input.h"
#include "tools/ros_dds.h"

namespace cellwatch::tools {

namespace {

struct ServeArgs {
  std::string cell;
  int domain = 0;
  int cycles = -1;
  double idle_s = 0;
  ReportOptions out;
  double rate_hz = 0;  // 0: the cell's live.rate_hz
};

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

void serve(const ServeArgs& a) {
  Scenario sc = load_scenario(a.cell);
  const std::unique_ptr<Engine> engine = make_engine(sc, a.cell, a.out.threads, a.out.dump);
  const std::span<const Sensor> sensors = engine->sensors();
  const size_t n = sensors.size();
  const double max_age = sc.engine.max_frame_age;
  const LiveTopics& topics = sc.cell.live;
  const double rate_hz = a.rate_hz > 0 ? a.rate_hz : topics.rate_hz;

  RosNode node(a.domain);
  LiveInput input(node, sensors, topics, sc.robot ? sc.robot->model.get() : nullptr);
  const dds_entity_t report_writer = node.writer(&std_msgs_msg_dds__String__desc, topics.reports + "/report");
  const dds_entity_t scale_writer = node.writer(&std_msgs_msg_dds__Float64__desc, topics.reports + "/velocity_scale");
  const dds_entity_t safe_writer = node.writer(&std_msgs_msg_dds__Bool__desc, topics.reports + "/safe");

  CycleLog log({a.cycles > 0 ? a.cycles : 1500, false, sc.engine.fusion.max_clips, sc.engine.voxel_size, a.out.report,
                a.out.dump, "waiting", engine->sensors(), sc.robot ? sc.robot->model.get() : nullptr, a.cycles > 0, true,
                engine.get()});
  std::printf("cellwatch serve %s on domain %d: %zu sensor%s", a.cell.c_str(), a.domain, n, n == 1 ? "" : "s");
  for (size_t i = 0; i < n; ++i) std::printf(" %s (%s)", sensors[i].name().c_str(), topics.sensors[i].image.c_str());
  std::printf(", robot %s", sc.robot ? sc.robot->model->name().c_str() : "none");
  if (sc.robot)
    std::printf(" (%s; lookahead: the cell file's trajectory at the cycle's time)", topics.joint_states.c_str());
  if (rate_hz > 0)
    std::printf("; a cycle every %s s from the first frame on\n", number_text(1 / rate_hz).c_str());
  else
    std::printf("; a cycle on every new frame set\n");
  std::fflush(stdout);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::vector<FrameStatus> status(n);
  std::vector<std::string> problem(n);
  std::vector<SensorFrame> frames(n);
  std::vector<double> q(sc.robot ? static_cast<size_t>(sc.robot->model->dof()) : 0);
  JointConfigurations lookahead;
  std::string joint_problem;
  CycleReport explained;
  double last_cycle = -INFINITY, newest_seen = -INFINITY, clock_offset = -INFINITY;
  std::vector<double> latency_ms;
  const auto start = Clock::now();
  auto newest_arrival = start, first_cycle = start, next_tick = start;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(rate_hz > 0 ? 1 / rate_hz : 0));
  int cycles = 0;
  auto last_input = Clock::now();

  while (!g_stop && (a.cycles < 0 || cycles < a.cycles)) {
    if (input.poll()) last_input = Clock::now();
    const auto now = Clock::now();
    if (a.idle_s > 0 && ms_between(last_input, now) > 1000 * a.idle_s) break;
    if (input.newest() > newest_seen) {
      if (newest_seen == -INFINITY) next_tick = now + period;  // the others' first frames come too
      newest_seen = input.newest();
      newest_arrival = now;
      // The frames' clock against the wall clock: stamp minus arrival, at its largest (the frame
      // least delayed in transport and by a running cycle) — never ahead of the true clock.
      clock_offset = std::max(clock_offset, newest_seen - ms_between(start, now) / 1000);
    }
    double t;
    if (rate_hz > 0) {
      // Fixed rate: the cycle's time is the frames' clock now, so frames age while no new one
      // arrives and cycles go on (stale) when a camera stops.
      if (newest_seen == -INFINITY || now < next_tick) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      t = std::max(ms_between(start, now) / 1000 + clock_offset, last_cycle);
      next_tick = std::max(next_tick + period, now);  // a late cycle is not made up for
    } else {
      // A new frame set: every sensor's latest frame has the newest time and the joint state has
      // caught up with it — or max_frame_age has passed (wall clock) since the newest frame came,
      // and whatever has not come is missing or stale (an unsafe cycle naming it).
      const bool complete = input.oldest() == newest_seen && (!sc.robot || input.joint_time() >= newest_seen);
      const bool waited = ms_between(newest_arrival, now) > 1000 * max_age;
      if (!(newest_seen > last_cycle) || !(complete || waited)) {
        std::this_thread::sleep_for(std::chrono::microseconds(500));
        continue;
      }
      t = newest_seen;
    }
    last_cycle = t;
    const auto s0 = Clock::now();
    if (cycles == 0) first_cycle = s0;
    for (size_t i = 0; i < n; ++i) {
      const LiveFrame& f = input.frame(i);
      status[i] = f.stamp == -INFINITY ? FrameStatus::missing : f.status;
      problem[i] = status[i] == FrameStatus::missing && f.problem.empty()
                       ? "sensor " + sensors[i].name() + ": no frame received on " + topics.sensors[i].image
                       : f.problem;
      frames[i] = status[i] == FrameStatus::ok ? SensorFrame{f.depth.pixels, f.stamp} : SensorFrame{};
    }
    CycleInput in{t, frames, {}, {}};
    joint_problem.clear();
    if (sc.robot) {
      if (input.joint_state_at(t, max_age, q, joint_problem)) in.q_now = q;
      sc.robot->trajectory.lookahead(t, sc.robot->lookahead, lookahead);
      if (lookahead.count() > 0)
        in.lookahead = std::span<const double>(lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof()));
    }
    const auto s1 = Clock::now();
    const CycleReport& r = explain_input(engine->process(in), status, problem, joint_problem, explained);
    const auto s2 = Clock::now();
    const std::string line = to_json_line(r, a.out.dump);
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
  log.print_report_file(stdout);
}

}  // namespace

void add_serve_command(CommandLine& app) {
  auto args = std::make_shared<ServeArgs>();
  Command cmd = app.add_command(
      "serve",
      "Run the surveillance cycle on live depth images and joint states over DDS (ROS 2 wire-compatible): subscribes "
      "to /NAME/depth/image_rect_raw, /NAME/depth/camera_info per sensor and /joint_states; publishes "
      "/cellwatch/report (the JSON line), /cellwatch/velocity_scale and /cellwatch/safe (the cell file's live "
      "section renames them).");
  cmd.add_option("cell", args->cell, "Cell YAML file (a scenario file: sensors, clip box, robot, engine)")
      .required()
      .check(Check::existing_file());
  cmd.add_option("--domain", args->domain, "DDS domain (ROS_DOMAIN_ID), default 0").check(Check::range(0, 232));
  cmd.add_option("--cycles", args->cycles, "Stop after this many cycles (default: on SIGINT/SIGTERM)")
      .check(Check::positive());
  cmd.add_option("--idle", args->idle_s, "Stop when no frame has arrived for this many seconds (default: never)")
      .check(Check::positive());
  cmd.add_option("--rate", args->rate_hz,
                  "Cycle at this fixed rate (Hz) on every sensor's latest frame instead of on every new frame set "
                  "(default: the cell's live.rate_hz)")
      .check(Check::positive());
  add_report_options(cmd, args->out, "cell");
  cmd.callback([args] { serve(*args); });
}

}  // namespace cellwatch::tools
