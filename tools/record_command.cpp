// cellwatch record SCENARIO --out DIR: the simulated cell written as a recording — a frame set
// (sensors/frame_set.h: calibrations, frames.yaml, one depth image per sensor per frame), the
// robot's joint states over time (sensors/joint_log.h) — what `cellwatch replay` reads, as a real
// cell's cameras and controller would deliver it — and the objects' true poses per frame
// (sensors/truth_log.h), which a real cell does not have.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/robot_config.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_scenario.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"
#include "sensors/frame_set.h"
#include "sensors/joint_log.h"
#include "sensors/truth_log.h"
#include "tools/command_line.h"
#include "tools/progress.h"
#include "tools/recording.h"
#include "tools/simulated_cell.h"

namespace cellwatch::tools {

namespace {

struct RecordArgs {
  std::string scenario;
  std::string out;
  int frames = -1;
  int start = 0;
  std::string format = "png";
  bool no_noise = false;
  bool no_ground_truth = false;
  bool overwrite = false;
};

void record(const RecordArgs& a) {
  const DepthFileFormat format = parse_depth_file_format(a.format, "--format");
  SimulatedCell cell(a.scenario);
  const CellScenario& scenario = cell.scenario;
  CellSimulation& sim = cell.sim;
  const std::optional<RobotConfig>& robot = cell.robot;
  const std::optional<SimulatedRobot>& simulated_robot = cell.simulated_robot;
  const int frames = a.frames >= 0 ? a.frames : scenario.run.frames;
  FrameSetWriter writer(a.out, scenario.sensors, a.overwrite, format);
  std::optional<JointLogWriter> joints;
  if (robot) joints.emplace(joint_log_path(a.out), robot_joint_names(*robot->model));
  std::optional<TruthLogWriter> truth;
  if (!a.no_ground_truth) truth.emplace(a.out, scenario.objects);
  // An overwritten recording keeps no file of the old one that this one does not write.
  std::error_code ec;
  if (!robot) std::filesystem::remove(joint_log_path(a.out), ec);
  if (!truth) remove_truth_log(a.out);

  std::printf("cellwatch record %s -> %s: %d frames from %d at %.4g Hz, %zu sensors, depth %s%s%s%s\n",
              a.scenario.c_str(), a.out.c_str(), frames, a.start, scenario.run.rate_hz, scenario.sensors.size(),
              to_string(format), a.no_noise ? ", no noise" : "", robot ? ", joint states" : "",
              truth ? ", ground truth" : "");
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  Progress progress("frame", frames);
  for (int k = a.start; k < a.start + frames; ++k) {
    progress.update(k - a.start);
    const double t = scenario.run.frame_time(k);
    sim.render_frame(k, depth, ids, !a.no_noise);
    writer.write(k, t, depth);
    // The configuration the frame shows: the simulated robot's at the frame's time.
    if (joints) joints->write(t, simulated_robot->q());
    if (truth) truth->write(k, t);
  }
  progress.finish();
  std::printf("wrote %s/frames.yaml (%d frames)%s%s\n", a.out.c_str(), frames,
              robot ? (", " + joint_log_path(a.out)).c_str() : "", truth ? ", ground_truth.yaml/.csv" : "");
}

}  // namespace

void add_record_command(CommandLine& app) {
  auto args = std::make_shared<RecordArgs>();
  Command cmd = app.add_command(
      "record",
      "Simulate a scenario and write it as a recording: a frame set (per-sensor calibration, frames.yaml, one depth "
      "image per sensor per frame), the robot's joint states (joint_states.csv) and the objects' true poses "
      "(ground_truth.yaml/.csv), for `cellwatch replay`.");
  cmd.add_option("scenario", args->scenario, "Scenario YAML file").required().check(Check::existing_file());
  cmd.add_option("--out", args->out, "Directory of the frame set (created; an existing recording is not overwritten)")
      .required();
  cmd.add_option("--frames", args->frames, "Frames to record (default: the scenario's run.frames)")
      .check(Check::positive());
  cmd.add_option("--start", args->start, "First frame (default 0)").check(Check::non_negative());
  cmd.add_option("--format", args->format,
                  "Depth files: png (16-bit millimetres, 0 = invalid, as real tools write) or npy (float32 metres, "
                  "exact)")
      .check(Check::member({"png", "npy"}));
  cmd.add_flag("--no-noise", args->no_noise, "Noise-free sensors");
  cmd.add_flag("--no-ground-truth", args->no_ground_truth,
                "Do not write the objects' true poses (ground_truth.yaml, ground_truth.csv)");
  cmd.add_flag("--overwrite", args->overwrite, "Replace a recording already in --out");
  cmd.callback([args] { record(*args); });
}

}  // namespace cellwatch::tools
