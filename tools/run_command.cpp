// cellwatch run SCENARIO: simulate the cell's sensors, run every surveillance cycle, write the
// JSON Lines report and print a summary a person can read.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/ground_truth.h"
#include "engine/scenario.h"
#include "engine/simulated_input.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"
#include "tools/cell_check.h"
#include "tools/command_line.h"
#include "tools/report_options.h"
#include "tools/cycle_log.h"
#include "tools/fusion_provenance.h"
#include "tools/reading_causes.h"
#include "tools/true_points.h"

namespace cellwatch::tools {

namespace {

struct RunArgs {
  std::string scenario;
  int frames = -1;
  int start = 0;
  bool fusion_stats = false;
  ReportOptions out;
  bool no_noise = false;
  bool no_ground_truth = false;
  bool no_timing = false;
  int true_points = 0;
};

void run(const RunArgs& a) {
  Scenario sc = load_scenario(a.scenario);
  const std::unique_ptr<Engine> engine = make_engine(sc, a.scenario, a.out.threads, a.out.dump);
  CellSimulation sim(sc.cell);
  std::optional<SimulatedRobot> robot;
  if (sc.robot) robot.emplace(sim, *sc.robot);
  GroundTruth truth(sc.cell, sc.robot ? &*sc.robot : nullptr, sc.engine.known_objects, engine->surveilled_space());

  const int frames = a.frames >= 0 ? a.frames : sc.cell.run.frames;
  const bool ground_truth = !a.no_ground_truth;
  CycleLog log({frames, ground_truth, sc.engine.fusion.max_clips, sc.engine.voxel_size, a.out.report, a.out.dump, "simulation",
                engine->sensors(), sc.robot ? sc.robot->model.get() : nullptr, true, !a.no_timing, engine.get()});
  const int n = static_cast<int>(sc.cell.sensors.size());
  std::printf("cellwatch run %s: %d frames at %.4g Hz, %d sensor%s", a.scenario.c_str(), frames,
              sc.cell.run.rate_hz, n, n == 1 ? "" : "s");
  for (const Sensor& s : sc.cell.sensors) std::printf(" %s %dx%d", s.name().c_str(), s.width(), s.height());
  std::printf(", robot %s, %zu objects%s\n", sc.robot ? sc.robot->model->name().c_str() : "none",
              sc.cell.objects.size(), a.no_noise ? ", no noise" : "");
  {
    // The commissioning warnings of `cellwatch check` (without its timed cycles).
    CellCheck check(sc, *engine, CellCheck::Options{.timed_cycles = 0});
    check.print_warnings(stdout);
  }
  ReadingCauses reading_causes(sc.cell.sensors);

  SimulatedInput input(sc, sim, robot ? &*robot : nullptr);
  std::vector<GroundTruth::Kind> kinds;
  std::vector<ObjectClass> classes;
  std::vector<std::string> object_names;
  for (const SceneObject& o : sc.cell.objects) object_names.push_back(o.name());
  FusionProvenance provenance(std::move(object_names));
  std::optional<TruePoints> true_points;
  if (a.true_points > 0 && ground_truth) true_points.emplace(sc.cell, sc.engine.known_objects, TruePoints::Config{a.true_points});
  const auto wall0 = Clock::now();

  for (int k = a.start; k < a.start + frames; ++k) {
    const double t = sc.cell.run.frame_time(k);
    const auto s0 = Clock::now();
    const CycleInput& in = input.frame(k, !a.no_noise);
    const auto s1 = Clock::now();
    const CycleReport& r = engine->process(in);
    const auto s2 = Clock::now();
    TruthCheck check;
    kinds.clear();
    if (ground_truth) {
      truth.set_time(t, input.q_true());
      check = check_against_truth(truth, r, kinds, classes);
    }
    if (a.fusion_stats) provenance.add(*engine, r, input.ids(), kinds);
    if (true_points) true_points->add(t, *engine, r);
    // Why it stopped: the colliding object's segments, their no-reading pixels named by the
    // simulation (beyond range, nearer than the minimum).
    const CycleReport* line = &r;
    CycleReport explained;
    if (r.collision) {
      explained = r;
      reading_causes.render(sim.world().scene());
      reading_causes.refine(explained.collision_explain, *engine, input.depth());
      line = &explained;
    }
    log.add(*line, k, t, ms_between(s0, s1), ms_between(s1, s2), check);
  }
  log.print_summary(ms_between(wall0, Clock::now()) / 1000, stdout);
  if (a.fusion_stats) provenance.print(stdout);
  if (true_points) true_points->print(stdout);
  log.print_report_file(stdout);
}

}  // namespace

void add_run_command(CommandLine& app) {
  auto args = std::make_shared<RunArgs>();
  Command cmd = app.add_command(
      "run",
      "Simulate a scenario's sensors and run every surveillance cycle: writes the JSON Lines report (one object per "
      "cycle) and prints a summary (cycle times, safety, distances, collisions, pseudo-objects against the "
      "simulation's ground truth).");
  cmd.add_option("scenario", args->scenario, "Scenario YAML file").required().check(Check::existing_file());
  cmd.add_option("--frames", args->frames, "Frames to run (default: the scenario's run.frames)").check(Check::positive());
  cmd.add_option("--start", args->start, "First frame to run (default 0)").check(Check::non_negative());
  cmd.add_flag("--fusion-stats", args->fusion_stats,
                "Print where fusion's tuples and fused objects come from (per sensor, segment kind, true object)");
  cmd.add_flag("--no-timing", args->no_timing,
                "Write every stage time in the report as 0, so that equal runs give byte-identical reports");
  cmd.add_flag("--no-noise", args->no_noise, "Noise-free sensors");
  cmd.add_flag("--no-ground-truth", args->no_ground_truth, "Skip the ground-truth analysis (pseudo-objects, soundness)");
  cmd.add_option("--true-points", args->true_points,
                 "Per cycle, sample this many points in each part of every unknown true object and count those in S "
                 "outside every fused object (the summary's `true points` lines; default 0: off)")
      .check(Check::non_negative());
  add_report_options(cmd, args->out, "scenario");
  cmd.callback([args] { run(*args); });
}

}  // namespace cellwatch::tools
