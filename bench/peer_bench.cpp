// cellwatch beside the peer an integrator would build today (bench/peer_pipeline.h: MoveIt-style
// self filter, OctoMap insertPointCloud, FCL distance from the zones to the octree, unknown =
// free) and the pixel floor, on identical simulated frames, in one run:
//   build/bench/cellwatch_peer_bench [--frames N] [--only NAME] [--threads T]
// Per configuration it renders each frame once (with noise), hands the same images to cellwatch's
// Engine::process, to the peer at every resolution and to the pixel floor (one pass reading every
// pixel, writing one byte per pixel), times each, and checks each pipeline's answer against the
// simulation's ground truth at the same zones: under-estimated danger (a true unknown object wholly
// inside S nearer to a zone than the reported distance), missed collisions (a true object meets a
// zone, the pipeline reports none) and false stops (a stop with no object meeting a zone).
#include <benchmark/benchmark.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/peer_pipeline.h"
#include "engine/engine.h"
#include "engine/ground_truth.h"
#include "engine/scenario.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"

namespace cellwatch {
namespace {

using Clock = std::chrono::steady_clock;
double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

struct Configuration {
  const char* name;
  const char* file;  // relative to the source tree
  int start, frames;  // the frames run (default; --frames overrides the count)
};
// The paper cells at 22 s: the worker walks in at 20 s towards the conveyor's end in the robot's
// working region (README "Run the paper's cell"). The hidden approach from 4.7 s: the robot reaches
// down onto the hidden cart. Few frames: the peer at 2 cm costs seconds per cycle (README
// "Performance"); --frames runs more.
constexpr Configuration kConfigurations[] = {
    {"paper_cell", "scenarios/paper_cell.yaml", 330, 12},
    {"four_640x480", "scenarios/four_640x480.yaml", 330, 3},
    {"eight_sensors", "scenarios/eight_sensors.yaml", 330, 4},
    {"hidden_approach", "scenarios/hidden_approach.yaml", 70, 24},
};
constexpr double kResolutions[] = {0.02, 0.05};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// One pipeline's times and answers against ground truth over a run.
struct Tally {
  explicit Tally(std::string n) : name(std::move(n)) {}
  std::string name;
  std::vector<double> ms, distances;
  int under = 0, missed = 0, false_stops = 0;
  double worst_under = 0;  // m: the largest reported - true distance

  void add(double ms_cycle, bool stop, double reported, double truth) {
    ms.push_back(ms_cycle);
    distances.push_back(stop ? 0.0 : reported);
    const bool true_collision = truth <= 0;
    if (!stop && reported > truth + 1e-6) {
      ++under;
      worst_under = std::max(worst_under, std::min(reported, 10.0) - truth);
    }
    missed += true_collision && !stop;
    false_stops += stop && !true_collision;
  }
};

void run_configuration(const Configuration& c, int frames, int threads) {
  Scenario sc = load_scenario(std::string(CELLWATCH_SOURCE_DIR) + "/" + c.file);
  sc.engine.threads = threads;
  Engine engine(sc.engine);
  std::vector<std::unique_ptr<PeerPipeline>> peers;
  for (const double res : kResolutions)
    peers.push_back(std::make_unique<PeerPipeline>(
        PeerPipeline::Config{.resolution = res, .max_range = 0, .crop = sc.cell.clip_box}, sc.engine));
  CellSimulation sim(sc.cell);
  SimulatedRobot robot(sim, *sc.robot);
  GroundTruth truth(sc.cell, &*sc.robot, sc.engine.known_objects, engine.surveilled_space());

  const int n = static_cast<int>(sc.cell.sensors.size());
  std::printf("\n%s: %d sensors", c.name, n);
  for (const Sensor& s : sc.cell.sensors) std::printf(" %dx%d", s.width(), s.height());
  std::printf(", frames %d..%d (t = %.2f..%.2f s), cellwatch on %d thread%s, the peer on one\n", c.start,
              c.start + frames - 1, sc.cell.run.frame_time(c.start), sc.cell.run.frame_time(c.start + frames - 1),
              threads, threads == 1 ? "" : "s");
  std::fflush(stdout);

  Tally cw("cellwatch"), floor("pixel floor");
  std::vector<Tally> peer;
  for (const double res : kResolutions) peer.emplace_back("peer " + std::to_string(static_cast<int>(std::lround(res * 100))) + " cm");
  std::vector<std::vector<double>> stage_ms(peers.size(), std::vector<double>(3, 0));
  int true_collisions = 0;
  std::vector<double> true_distances;
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  std::vector<SensorFrame> inputs(n);
  JointConfigurations lookahead;
  std::vector<unsigned char> floor_out;

  for (int k = c.start; k < c.start + frames; ++k) {
    const double t = sc.cell.run.frame_time(k);
    sim.render_frame(k, depth, ids, true);
    size_t pixels = 0;
    for (int i = 0; i < n; ++i) {
      inputs[i] = {depth[i].pixels, t};
      pixels += depth[i].pixels.size();
    }
    sc.robot->trajectory.lookahead(t, sc.robot->lookahead, lookahead);
    const CycleInput in{t, inputs, robot.q(),
                        std::span<const double>(lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof()))};
    const bool warm_up = k == c.start;  // the first cycle sizes every buffer: not timed

    const auto t0 = Clock::now();
    const CycleReport& r = engine.process(in);
    const double cw_ms = ms_between(t0, Clock::now());
    std::vector<const PeerPipeline::Result*> answers;
    std::vector<double> peer_ms;
    for (const auto& peer_pipeline : peers) {
      const auto t1 = Clock::now();
      answers.push_back(&peer_pipeline->process(in));
      peer_ms.push_back(ms_between(t1, Clock::now()));
    }
    // Ground truth at the zones both pipelines measure from (the peer generates the same zones).
    truth.set_time(t, in.q_now);
    const double true_d = truth.object_distance(peers[0]->zones());
    true_distances.push_back(true_d);
    true_collisions += true_d <= 0;
    if (!warm_up) {
      cw.add(cw_ms, !r.safe, r.min_distance, true_d);
      for (size_t p = 0; p < peers.size(); ++p) {
        peer[p].add(peer_ms[p], answers[p]->collision, answers[p]->min_distance, true_d);
        stage_ms[p][0] += answers[p]->filter_ms;
        stage_ms[p][1] += answers[p]->insert_ms;
        stage_ms[p][2] += answers[p]->distance_ms;
      }
    }

    floor_out.resize(pixels);
    const auto t2 = Clock::now();
    size_t q = 0;
    for (const SensorFrame& f : inputs)
      for (const float d : f.depth) floor_out[q++] = d > 0;
    benchmark::DoNotOptimize(floor_out.data());
    if (!warm_up) floor.add(ms_between(t2, Clock::now()), false, 0, 0);
    if ((k - c.start) % 10 == 9) {
      std::printf("  .. frame %d\n", k);
      std::fflush(stdout);
    }
  }

  const double cw_mid = quantile(cw.ms, 0.5), floor_mid = quantile(floor.ms, 0.5);
  std::printf("  %-13s %10s %10s %12s %12s %14s %14s\n", "pipeline", "median ms", "p99 ms", "cw / this", "this / floor",
              "min dist m", "median dist m");
  auto row = [&](const Tally& x) {
    const double mid = quantile(x.ms, 0.5);
    std::printf("  %-13s %10.3f %10.3f %12.4g %12.4g", x.name.c_str(), mid, quantile(x.ms, 0.99), cw_mid / mid,
                mid / floor_mid);
    if (&x == &floor) std::printf(" %14s %14s\n", "-", "-");
    else std::printf(" %14.3f %14.3f\n", *std::min_element(x.distances.begin(), x.distances.end()), quantile(x.distances, 0.5));
  };
  row(cw);
  for (const Tally& x : peer) row(x);
  row(floor);
  std::printf("  %-13s %10s %10s %12s %12s %14.3f %14.3f\n", "truth", "", "", "", "",
              *std::min_element(true_distances.begin() + 1, true_distances.end()),
              quantile(std::vector<double>(true_distances.begin() + 1, true_distances.end()), 0.5));
  for (size_t p = 0; p < peers.size(); ++p) {
    const double m = static_cast<double>(std::max<size_t>(peer[p].ms.size(), 1));
    std::printf("  %s stages, mean ms: self filter %.2f, insertPointCloud %.2f, FCL distance %.2f; %ld occupied leaves at the end\n",
                peer[p].name.c_str(), stage_ms[p][0] / m, stage_ms[p][1] / m, stage_ms[p][2] / m, peers[p]->occupied_leaves());
  }
  std::printf("  safety over %zu cycles (%d with a true collision):\n", cw.ms.size(), true_collisions - (true_distances[0] <= 0));
  std::printf("  %-13s %16s %16s %18s %12s\n", "pipeline", "under-estimates", "worst under m", "missed collisions",
              "false stops");
  auto safety = [](const Tally& x) {
    std::printf("  %-13s %16d %16.3f %18d %12d\n", x.name.c_str(), x.under, x.worst_under, x.missed, x.false_stops);
  };
  safety(cw);
  for (const Tally& x : peer) safety(x);
  std::fflush(stdout);
}

}  // namespace
}  // namespace cellwatch

int main(int argc, char** argv) {
  CLI::App app{"cellwatch beside an OctoMap + FCL peer (MoveIt-style) and the pixel floor, on identical frames"};
  int frames = 0, threads = 1;
  std::string only;
  app.add_option("--frames", frames, "Frames per configuration (default: each configuration's own count)")
      ->check(CLI::PositiveNumber);
  app.add_option("--only", only, "Run one configuration: paper_cell, four_640x480, eight_sensors, hidden_approach");
  app.add_option("--threads", threads, "cellwatch's per-sensor workers (default 1, as the peer; 0: every core)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  bool any = false;
  try {
    for (const cellwatch::Configuration& c : cellwatch::kConfigurations) {
      if (!only.empty() && only != c.name) continue;
      any = true;
      cellwatch::run_configuration(c, frames > 0 ? std::max(frames, 2) : c.frames, threads);
    }
  } catch (const cellwatch::ConfigError& e) {
    std::fprintf(stderr, "peer_bench: %s\n", e.what());
    return 1;
  }
  if (!any) {
    std::fprintf(stderr, "peer_bench: unknown configuration '%s'\n", only.c_str());
    return 2;
  }
  return 0;
}
