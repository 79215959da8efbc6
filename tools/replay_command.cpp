// cellwatch replay CELL.yaml DIR: the surveillance cycle on a recording (a frame set with its
// joint states, e.g. from `cellwatch record` or a real cell) instead of a simulation. The cell file
// gives the clip box, robot, margins and engine section; the sensors are the recording's
// calibrations, which must match the cell file's. Each cycle takes every sensor's latest frame not
// newer than the cycle time; what is missing, unreadable or stale makes that cycle unsafe with a
// reason, as on a live cell. Report, summary and --dump are `cellwatch run`'s (tools/cycle_log.h).
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/ground_truth.h"
#include "engine/scenario.h"
#include "sensors/config_error.h"
#include "sensors/frame_set.h"
#include "sensors/joint_log.h"
#include "sensors/number_text.h"
#include "sensors/truth_log.h"
#include "tools/command_line.h"
#include "tools/report_options.h"
#include "tools/cycle_log.h"
#include "tools/recorded_input.h"
#include "tools/recording.h"

namespace cellwatch::tools {

namespace {

struct ReplayArgs {
  std::string cell;
  std::string dir;
  int frames = -1;
  int start = 0;
  double rate_hz = 0;
  ReportOptions out;
  bool no_ground_truth = false;
  std::string lookahead = "trajectory";
};

// Calibrations agree when they describe the same camera up to the rounding of a file written
// with fewer digits: a micro-pixel, a micrometre, 1e-9 of a rotation entry.
void check_same_sensor(const Sensor& cell, const std::string& cell_where, const Sensor& recorded,
                       const std::string& recorded_file) {
  std::string what;
  auto differ = [&](const char* key, double a, double b, double tol) {
    if (what.empty() && !(std::fabs(a - b) <= tol))
      what = std::string(key) + " " + exact_number_text(b) + " (recorded) vs " + exact_number_text(a) + " (cell)";
  };
  differ("image_width", cell.width(), recorded.width(), 0);
  differ("image_height", cell.height(), recorded.height(), 0);
  differ("fx", cell.intrinsics().fx, recorded.intrinsics().fx, 1e-6);
  differ("fy", cell.intrinsics().fy, recorded.intrinsics().fy, 1e-6);
  differ("cx", cell.intrinsics().cx, recorded.intrinsics().cx, 1e-6);
  differ("cy", cell.intrinsics().cy, recorded.intrinsics().cy, 1e-6);
  if (what.empty() && cell.depth_kind() != recorded.depth_kind())
    what = std::string("depth ") + to_string(recorded.depth_kind()) + " (recorded) vs " + to_string(cell.depth_kind()) +
           " (cell)";
  differ("range min", cell.min_range(), recorded.min_range(), 1e-6);
  differ("range max", cell.max_range(), recorded.max_range(), 1e-6);
  const char* axes[3] = {"pose position x", "pose position y", "pose position z"};
  for (int r = 0; r < 3; ++r) {
    differ(axes[r], cell.X_WS().t[r], recorded.X_WS().t[r], 1e-6);
    for (int c = 0; c < 3; ++c) differ("pose rotation", cell.X_WS().R.m[r][c], recorded.X_WS().R.m[r][c], 1e-9);
  }
  if (!what.empty())
    throw ConfigError(recorded_file + ": calibration of sensor '" + cell.name() + "' does not match " + cell_where +
                      ": " + what);
}

// The recording's sensor for each of the cell's sensors (cell order); throws naming both sides.
std::vector<int> match_sensors(const CellScenario& cell, const FrameSet& set) {
  std::vector<int> map;
  std::string recorded;
  for (const Sensor& s : set.sensors()) recorded += (recorded.empty() ? "" : ", ") + s.name();
  for (size_t i = 0; i < cell.sensors.size(); ++i) {
    const Sensor& s = cell.sensors[i];
    const int j = set.sensor_index(s.name());
    if (j < 0)
      throw ConfigError(cell.path + ": sensors[" + std::to_string(i) + "] '" + s.name() + "' is not in the recording " +
                        set.directory() + "/frames.yaml (sensors: " + recorded + ")");
    check_same_sensor(s, cell.path + " sensors[" + std::to_string(i) + "]", set.sensors()[static_cast<size_t>(j)],
                      set.directory() + "/" + s.name() + ".yaml");
    map.push_back(j);
  }
  for (const Sensor& s : set.sensors()) {
    bool found = false;
    for (const Sensor& c : cell.sensors) found = found || c.name() == s.name();
    if (!found)
      throw ConfigError(set.directory() + "/frames.yaml: sensor '" + s.name() + "' is not among " + cell.path +
                        "'s sensors");
  }
  return map;
}

void replay(const ReplayArgs& a) {
  Scenario sc = load_scenario(a.cell);
  const FrameSet set = FrameSet::open(a.dir);
  const std::vector<int> recorded = match_sensors(sc.cell, set);
  const int n = static_cast<int>(recorded.size());
  // The recording's calibrations are what the images were taken with.
  for (int i = 0; i < n; ++i) sc.engine.sensors[static_cast<size_t>(i)] = set.sensors()[static_cast<size_t>(recorded[static_cast<size_t>(i)])].config();
  const std::unique_ptr<Engine> engine = make_engine(sc, a.cell, a.out.threads, a.out.dump);
  const bool log_lookahead = a.lookahead == "log";

  std::optional<JointLog> joints;
  if (sc.robot) joints.emplace(JointLog::load(joint_log_path(a.dir)));
  // Ground truth when the recording has it (a simulation's): the same analysis as `cellwatch run`.
  std::optional<TruthLog> truth_log;
  // With --rate a cycle is not at a recorded frame: no ground truth to compare with.
  if (!a.no_ground_truth && a.rate_hz <= 0 && TruthLog::exists(a.dir)) truth_log.emplace(TruthLog::load(a.dir));
  GroundTruth truth(sc.cell, sc.robot ? &*sc.robot : nullptr, sc.engine.known_objects, engine->surveilled_space());
  std::vector<GroundTruth::TrueObject> true_scene;
  if (truth_log)
    for (const RecordedObject& o : truth_log->objects()) {
      true_scene.push_back({o.name, {}});
      for (const Shape& shape : o.parts) true_scene.back().parts.push_back({shape, Pose::identity()});
    }
  std::vector<GroundTruth::Kind> kinds;
  std::vector<ObjectClass> classes;

  // Cycle times: one cycle per recorded frame, or a fixed rate from the first frame's time.
  const int recorded_frames = set.frame_count();
  if (a.start > 0 && a.start >= recorded_frames && a.rate_hz <= 0)
    throw ConfigError("--start " + std::to_string(a.start) + ": " + a.dir + " has " + std::to_string(recorded_frames) +
                      " frames");
  int cycles = 0;
  if (recorded_frames > 0) {
    if (a.rate_hz > 0) {
      const double span = set.time(recorded_frames - 1) - set.time(0);
      cycles = std::max(0, static_cast<int>(std::floor(span * a.rate_hz + 1e-9)) + 1 - a.start);
    } else {
      cycles = recorded_frames - a.start;
    }
  }
  if (a.frames >= 0) cycles = std::min(cycles, a.frames);
  auto cycle_time = [&](int c) { return a.rate_hz > 0 ? set.time(0) + (a.start + c) / a.rate_hz : set.time(a.start + c); };
  auto cycle_frame = [&](int c) { return a.rate_hz > 0 ? static_cast<long>(a.start + c) : set.frame_number(a.start + c); };

  CycleLog log({cycles, truth_log.has_value(), sc.engine.fusion.max_clips, sc.engine.voxel_size, a.out.report, a.out.dump, "reading",
                engine->sensors(), sc.robot ? sc.robot->model.get() : nullptr, true, true, engine.get()});
  std::printf("cellwatch replay %s %s: %d cycles (%s), %d sensor%s", a.cell.c_str(), a.dir.c_str(), cycles,
              a.rate_hz > 0 ? ("at " + number_text(a.rate_hz, 4) + " Hz").c_str() : "one per recorded frame", n,
              n == 1 ? "" : "s");
  for (const Sensor& s : engine->sensors()) std::printf(" %s %dx%d", s.name().c_str(), s.width(), s.height());
  std::printf(", depth %s, robot %s%s\n", to_string(set.depth_format()),
              sc.robot ? sc.robot->model->name().c_str() : "none",
              sc.robot ? (log_lookahead ? ", lookahead from the joint log" : ", lookahead from the trajectory") : "");

  RecordedInput input(set, joints ? &*joints : nullptr, sc.robot ? &*sc.robot : nullptr,
                      {recorded, sc.engine.max_frame_age, log_lookahead});
  const auto wall0 = Clock::now();

  for (int c = 0; c < cycles; ++c) {
    const double t = cycle_time(c);
    const auto s0 = Clock::now();
    const CycleInput& in = input.at(t);
    const auto s1 = Clock::now();
    const CycleReport& r = input.explain(engine->process(in));
    const auto s2 = Clock::now();
    // Ground truth of the frame the cycle is at (recorded frames only; the robot where the joint log says).
    TruthCheck check;
    if (truth_log) {
      const int line = truth_log->find_frame(static_cast<int>(cycle_frame(c)));
      if (line >= 0 && (!sc.robot || !in.q_now.empty())) {
        const std::span<const Pose> poses = truth_log->poses(line);
        size_t p = 0;
        for (GroundTruth::TrueObject& o : true_scene)
          for (PlacedShape& part : o.parts) part.X_WP = poses[p++];
        truth.set_scene(true_scene, in.q_now);
        check = check_against_truth(truth, r, kinds, classes);
      }
    }
    log.add(r, cycle_frame(c), t, ms_between(s0, s1), ms_between(s1, s2), check);
  }
  log.print_summary(ms_between(wall0, Clock::now()) / 1000, stdout);
  log.print_report_file(stdout);
}

}  // namespace

void add_replay_command(CommandLine& app) {
  auto args = std::make_shared<ReplayArgs>();
  Command cmd = app.add_command(
      "replay",
      "Run every surveillance cycle on a recording (frame set and joint states, e.g. from `cellwatch record`): the "
      "cell file gives clip box, robot, margins and engine; the sensors are the recording's calibrations. Writes the "
      "same report and summary as `cellwatch run`.");
  cmd.add_option("cell", args->cell, "Cell YAML file (a scenario file; its sensors must match the recording's)")
      .required()
      .check(Check::existing_file());
  cmd.add_option("dir", args->dir, "Recording: the frame set's directory").required().check(Check::existing_directory());
  cmd.add_option("--frames", args->frames, "Cycles to run (default: all)").check(Check::positive());
  cmd.add_option("--start", args->start, "First recorded frame (or, with --rate, first cycle) (default 0)")
      .check(Check::non_negative());
  cmd.add_option("--rate", args->rate_hz,
                  "Cycles at this rate from the first frame's time (default: one cycle per recorded frame, at its time)")
      .check(Check::positive());
  cmd.add_option("--lookahead", args->lookahead,
                  "Future configurations from the cell file's trajectory (default) or from the joint log's later "
                  "samples (offline the future is known)")
      .check(Check::member({"trajectory", "log"}));
  cmd.add_flag("--no-ground-truth", args->no_ground_truth,
                "Skip the ground-truth analysis even when the recording has one (ground_truth.yaml)");
  add_report_options(cmd, args->out, "cell");
  cmd.callback([args] { replay(*args); });
}

}  // namespace cellwatch::tools
