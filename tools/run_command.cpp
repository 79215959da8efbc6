// cellwatch run SCENARIO: simulate the cell's sensors, run every surveillance cycle, write the
// JSON Lines report and print a summary a person can read.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/ground_truth.h"
#include "engine/report_json.h"
#include "engine/scenario.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"
#include "tools/cell_check.h"
#include "tools/fusion_provenance.h"
#include "tools/reading_causes.h"
#include "tools/stop_cause.h"
#include "tools/text_format.h"

namespace cellwatch::tools {

namespace {

struct RunArgs {
  std::string scenario;
  int frames = -1;
  int start = 0;
  bool fusion_stats = false;
  std::string report;
  bool dump = false;
  bool no_noise = false;
  bool no_ground_truth = false;
  int threads = -1;
};

using Clock = std::chrono::steady_clock;
double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

const char* truth_name(GroundTruth::Kind k) {
  return k == GroundTruth::Kind::object ? "object" : k == GroundTruth::Kind::pseudo ? "pseudo" : "robot";
}

// Unsafe cycles grouped by cause: how many, the first one's explanation and its fix.
struct CauseTally {
  int cycles = 0;
  long first_frame = -1;
  StopExplanation first;
};

// One row of the timeline: a stretch of simulated time.
struct Bucket {
  double t0 = 0, t1 = 0;
  double min_distance = INFINITY;
  int cycles = 0, collisions = 0, unsafe = 0, pseudo = 0;
  double scale = 0;
};

void run(const RunArgs& a) {
  Scenario sc = load_scenario(a.scenario);
  if (a.threads >= 0) sc.engine.threads = a.threads;
  sc.engine.report_known_volumes = a.dump;
  std::unique_ptr<Engine> engine;
  try {
    engine = std::make_unique<Engine>(sc.engine);
  } catch (const ConfigError& e) {
    throw ConfigError(a.scenario + ": " + e.what());
  }
  CellSimulation sim(sc.cell);
  std::optional<SimulatedRobot> robot;
  if (sc.robot) robot.emplace(sim, *sc.robot);
  GroundTruth truth(sc.cell, sc.robot ? &*sc.robot : nullptr, sc.engine.known_objects, engine->surveilled_space());
  const bool ground_truth = !a.no_ground_truth;

  std::ofstream report;
  if (!a.report.empty()) {
    report.open(a.report);
    if (!report) throw ConfigError(a.report + ": cannot write the report");
  }
  const int frames = a.frames >= 0 ? a.frames : sc.cell.run.frames;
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
  std::vector<CauseTally> causes(static_cast<size_t>(StopCause::cause_count));
  std::vector<std::string> link_names;
  if (sc.robot)
    for (int l = 0; l < sc.robot->model->link_count(); ++l) link_names.push_back(sc.robot->model->link(l).name);

  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  std::vector<SensorFrame> inputs(n);
  JointConfigurations lookahead;
  std::vector<GroundTruth::Kind> kinds;
  std::vector<double> engine_ms, sim_ms, distances;
  StageTimes stage_sum;
  std::vector<double> fused_counts, robot_piece_counts, pseudo_counts, clip_counts;
  int cover_cycles = 0, known_cover_cycles = 0;
  long covers = 0, voxel_misses = 0;
  double voxel_pruned = 0, voxels_marked = 0, grouped = 0;
  std::vector<std::string> object_names;
  for (const SceneObject& o : sc.cell.objects) object_names.push_back(o.name());
  FusionProvenance provenance(std::move(object_names));
  std::map<std::string, int> unsafe_reasons;
  int safe = 0, collisions = 0, cycles_with_pseudo = 0, unsound = 0;
  long first_collision = -1;
  std::string first_collision_text;
  double scale_sum = 0;
  const int bucket_count = std::clamp(frames / 15, 1, 12);
  std::vector<Bucket> buckets(bucket_count);
  const auto wall0 = Clock::now();

  for (int k = a.start; k < a.start + frames; ++k) {
    const double t = sc.cell.run.frame_time(k);
    const auto s0 = Clock::now();
    sim.render_frame(k, depth, ids, !a.no_noise);
    const auto s1 = Clock::now();
    for (int i = 0; i < n; ++i) inputs[i] = {depth[i].pixels, t};
    CycleInput in{t, inputs, {}, {}};
    if (sc.robot) {
      in.q_now = robot->q();
      sc.robot->trajectory.lookahead(t, sc.robot->lookahead, lookahead);
      if (lookahead.count() > 0)
        in.lookahead = std::span<const double>(lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof()));
    }
    const CycleReport& r = engine->process(in);
    const auto s2 = Clock::now();
    sim_ms.push_back(ms_between(s0, s1));
    engine_ms.push_back(ms_between(s1, s2));
    for (const StageTimes::Step& step : StageTimes::steps) stage_sum.*step.ms += r.stage_ms.*step.ms;

    int pseudo = -1;
    double true_distance = NAN;
    if (ground_truth) {
      truth.set_time(t, in.q_now);
      truth.classify(r.fused_objects, kinds);
      pseudo = 0;
      for (size_t j = 0; j < kinds.size(); ++j)
        pseudo += kinds[j] == GroundTruth::Kind::pseudo && !(j < r.robot_piece.size() && r.robot_piece[j]);
      pseudo_counts.push_back(pseudo);
      cycles_with_pseudo += pseudo > 0;
      true_distance = truth.object_distance(r.safety_zones);
      // The reported distance must never exceed the true one (noise aside: margins are statistical).
      if (r.safe && std::isfinite(r.min_distance) && r.min_distance > true_distance + 1e-6) ++unsound;
    }
    if (a.fusion_stats) provenance.add(*engine, r, ids, kinds);
    clip_counts.push_back(r.fusion_clips);
    covers += r.fusion_covers;
    cover_cycles += r.fusion_covers > 0;
    known_cover_cycles += r.fusion_known_covers > 0;
    voxel_misses += r.voxel_misses;
    grouped += r.fusion_grouped;
    voxel_pruned += r.fusion_voxel_pruned;
    voxels_marked += static_cast<double>(r.voxels_marked);
    if (r.safe) {
      ++safe;
      if (std::isfinite(r.min_distance)) distances.push_back(r.min_distance);
    } else {
      ++unsafe_reasons[to_string(r.reason)];
    }
    if (r.collision) {
      ++collisions;
      if (first_collision < 0) {
        first_collision = k;
        first_collision_text = r.reason_text;
      }
    }
    fused_counts.push_back(r.fused);
    robot_piece_counts.push_back(r.robot_pieces);
    scale_sum += r.velocity_scale;
    Bucket& b = buckets[std::min(bucket_count - 1, (k - a.start) * bucket_count / std::max(frames, 1))];
    if (b.cycles == 0) b.t0 = t;
    b.t1 = t;
    ++b.cycles;
    b.collisions += r.collision;
    b.unsafe += !r.safe;
    b.pseudo += std::max(pseudo, 0);
    b.scale += r.velocity_scale;
    if (r.safe) b.min_distance = std::min(b.min_distance, r.min_distance);
    if (!r.safe) b.min_distance = std::min(b.min_distance, 0.0);

    // Why it stopped: the colliding object's segments, their no-reading pixels named by the
    // simulation (beyond range, nearer than the minimum), ground truth where there is one.
    ReportTruth report_truth;
    if (ground_truth) {
      if (r.collision && r.collision_object < static_cast<int>(kinds.size())) report_truth.collision = truth_name(kinds[r.collision_object]);
      if (r.closest_object >= 0 && r.closest_object < static_cast<int>(kinds.size())) report_truth.closest = truth_name(kinds[r.closest_object]);
    }
    const CycleReport* line = &r;
    CycleReport explained;
    if (!r.safe) {
      if (r.collision) {
        explained = r;
        reading_causes.render(sim.world().scene());
        for (SegmentExplanation& e : explained.collision_explain)
          if (e.segment >= 0) reading_causes.refine(e, engine->labels(e.sensor), depth[static_cast<size_t>(e.sensor)].pixels);
        line = &explained;
      }
      StopExplanation why = explain_stop(*line, sc.cell.sensors, report_truth.collision, link_names);
      CauseTally& tally = causes[static_cast<size_t>(why.cause)];
      if (tally.cycles++ == 0) {
        tally.first_frame = k;
        tally.first = std::move(why);
      }
    }
    if (report.is_open()) {
      const ReportExtra extra[] = {{"pseudo_objects", static_cast<double>(pseudo)},
                                   {"true_distance", true_distance}};
      report << to_json_line(*line, a.dump, ground_truth ? std::span<const ReportExtra>(extra) : std::span<const ReportExtra>(),
                             ground_truth ? &report_truth : nullptr)
             << '\n';
    }
  }
  const double wall_s = ms_between(wall0, Clock::now()) / 1000;

  // The summary.
  const double engine_total_s = mean(engine_ms) * frames / 1000;
  std::printf("\ncycles       %d in %.1f s wall; engine %.2f ms per cycle (median %.2f, p99 %.2f, max %.2f) = %.0f cycles/s;"
              " simulation %.2f ms per frame\n",
              frames, wall_s, mean(engine_ms), quantile(engine_ms, 0.5), quantile(engine_ms, 0.99),
              quantile(engine_ms, 1.0), frames / std::max(engine_total_s, 1e-9), mean(sim_ms));
  std::printf("stages       mean ms:");
  for (const StageTimes::Step& step : StageTimes::steps)
    std::printf("%s %s %.2f", &step == StageTimes::steps ? "" : ",", step.name, stage_sum.*step.ms / std::max(frames, 1));
  std::printf("\n");
  std::printf("safe         %d of %d cycles (%.1f %%)", safe, frames, 100.0 * safe / std::max(frames, 1));
  for (const auto& [why, count] : unsafe_reasons) std::printf("; %s %d", why.c_str(), count);
  std::printf("\n");
  if (first_collision >= 0)
    std::printf("collisions   %d cycles; first at frame %ld (t = %.2f s): %s\n", collisions, first_collision,
                sc.cell.run.frame_time(static_cast<int>(first_collision)), first_collision_text.c_str());
  else
    std::printf("collisions   none\n");
  if (safe < frames) {
    // Stops grouped by cause, most frequent first, with the first stop of each explained.
    std::vector<int> order;
    for (int c = 0; c < static_cast<int>(causes.size()); ++c)
      if (causes[c].cycles > 0) order.push_back(c);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return causes[x].cycles > causes[y].cycles; });
    const CauseTally& main_cause = causes[order.front()];
    std::printf("main cause   %s: %s of %s unsafe cycles (%s)\n", to_string(static_cast<StopCause>(order.front())),
                count_text(main_cause.cycles).c_str(), count_text(frames - safe).c_str(),
                percent_text(main_cause.cycles, frames - safe).c_str());
    std::printf("stops by cause:\n");
    for (const int c : order) {
      const CauseTally& t = causes[c];
      std::printf("  %6s  %s; first at frame %ld: %s\n          fix: %s\n", count_text(t.cycles).c_str(),
                  to_string(static_cast<StopCause>(c)), t.first_frame, t.first.text.c_str(), t.first.fix.c_str());
    }
  }
  if (!distances.empty())
    std::printf("min distance safe cycles: min %.3f m, 10%% %.3f m, median %.3f m, max %.3f m\n",
                quantile(distances, 0.0), quantile(distances, 0.1), quantile(distances, 0.5), quantile(distances, 1.0));
  std::printf("speed        mean velocity scale %.2f\n", scale_sum / std::max(frames, 1));
  std::printf("obstacles    per cycle: %.1f fused objects (obstacles, pseudo-objects included), after %.1f robot pieces "
              "explained by the known volumes were dropped\n",
              mean(fused_counts), mean(robot_piece_counts));
  std::printf("fusion       clips per cycle: mean %.0f, p99 %.0f, max %.0f (budget %d); covers (bounded-work fallback) "
              "%ld in %d cycles, all-known in %d; %.1f pieces per cycle merged into fragment groups\n",
              mean(clip_counts), quantile(clip_counts, 0.99), quantile(clip_counts, 1.0), sc.engine.fusion.max_clips,
              covers, cover_cycles, known_cover_cycles, grouped / std::max(frames, 1));
  if (sc.engine.voxel_size > 0)
    std::printf("voxels       %.0f marked by every sensor per cycle (%.3g m); %.1f partial tuples pruned per cycle; "
                "self-check: %ld fused objects with a vertex outside them\n",
                voxels_marked / std::max(frames, 1), sc.engine.voxel_size, voxel_pruned / std::max(frames, 1),
                voxel_misses);
  if (ground_truth) {
    std::printf("pseudo       %.2f pseudo-objects per cycle (no true object inside), in %d of %d cycles (%.1f %%)\n",
                mean(pseudo_counts), cycles_with_pseudo, frames, 100.0 * cycles_with_pseudo / std::max(frames, 1));
    std::printf("soundness    %d safe cycles reported a distance above the true one\n", unsound);
  }
  std::printf("\n  time span        min distance  speed  unsafe  collisions  pseudo-objects\n");
  for (const Bucket& b : buckets) {
    if (b.cycles == 0) continue;
    std::printf("  %6.1f-%6.1f s  %10s    %4.2f  %6d  %10d  %14d\n", b.t0, b.t1,
                std::isfinite(b.min_distance) ? (std::to_string(b.min_distance).substr(0, 5) + " m").c_str() : "none",
                b.scale / b.cycles, b.unsafe, b.collisions, b.pseudo);
  }
  if (a.fusion_stats) provenance.print(stdout);
  if (report.is_open()) std::printf("\nreport: %s (%d lines%s)\n", a.report.c_str(), frames, a.dump ? ", with geometry" : "");
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand(
      "run",
      "Simulate a scenario's sensors and run every surveillance cycle: writes the JSON Lines report (one object per "
      "cycle) and prints a summary (cycle times, safety, distances, collisions, pseudo-objects against the "
      "simulation's ground truth).");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--frames", args->frames, "Frames to run (default: the scenario's run.frames)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--report", args->report, "Write the JSON Lines report here");
  cmd->add_option("--start", args->start, "First frame to run (default 0)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--fusion-stats", args->fusion_stats,
                "Print where fusion's tuples and fused objects come from (per sensor, segment kind, true object)");
  cmd->add_flag("--dump", args->dump, "Add every fused object, known volume and safety zone (vertices, faces) to the report");
  cmd->add_flag("--no-noise", args->no_noise, "Noise-free sensors");
  cmd->add_flag("--no-ground-truth", args->no_ground_truth, "Skip the ground-truth analysis (pseudo-objects, soundness)");
  cmd->add_option("--threads", args->threads, "Worker threads for the per-sensor stage (default: the scenario's, 0 = all cores)");
  cmd->callback([args] { run(*args); });
}

}  // namespace cellwatch::tools
