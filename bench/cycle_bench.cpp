// The surveillance cycle, timed: the paper's configuration (2 sensors 160x120) with 0 to 6 unknown
// objects, 1 to 8 sensors (the shape of the paper's Fig. 3), and a modern one (4 sensors
// 640x480, as delivered and pooled in blocks). Frames are simulated (with noise) before timing; only Engine::process is timed, over
// CELLWATCH_BENCH_CYCLES cycles (default 200) after warm-up. Each benchmark reports the median
// and p99 cycle, the mean of every stage (wall-clock shares of the cycle), the heap allocations
// per cycle (tests/kernels/allocation_counter: every malloc), and the pixel floor: the median
// time of one pass that reads every input pixel of the cycle and writes one byte per pixel,
// measured beside every cycle, with the cycle's ratio to it.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench/recorded_cycles.h"
#include "engine/engine.h"
#include "engine/scenario.h"
#include "tests/kernels/allocation_counter.h"

namespace cellwatch {
namespace {

// A 4 x 4 x 2.7 m cell with the RX130 on its trajectory, `sensors` cameras around it (upper
// corners first, then wall middles, then lower corners) and `objects` unknown objects near it.
// `pool`: the engine watches the cameras in pool x pool blocks (engine.pool).
std::string cell_yaml(int sensors, int objects, int width, int height, int pool) {
  const double pos[8][3] = {{0.15, 0.15, 2.9}, {3.85, 3.85, 2.9}, {3.85, 0.15, 2.9}, {0.15, 3.85, 2.9},
                            {2.0, 0.15, 2.9},  {2.0, 3.85, 2.9},  {0.15, 2.0, 2.9},  {3.85, 2.0, 2.9}};
  const char* things[6] = {
      "{name: box_1, box: {center: [1.0, 1.2, 0.4], size: [0.4, 0.4, 0.8]}}",
      "{name: box_2, box: {center: [3.1, 1.1, 0.3], size: [0.5, 0.3, 0.6]}}",
      "{name: pole, cylinder: {center: [0.9, 3.0, 0.8], radius: 0.1, height: 1.6}}",
      "{name: ball, sphere: {center: [3.0, 2.9, 0.5], radius: 0.25}}",
      "{name: crate, box: {center: [2.0, 0.8, 0.35], size: [0.6, 0.4, 0.7]}}",
      "{name: worker, person: {path: [[3.2, 0.9], [0.8, 0.9]], speed: 0.3, height: 1.78}}"};
  std::ostringstream y;
  y << "cell: {clip_box: {min: [0.0, 0.0, 0.1], max: [4.0, 4.0, 2.7]}}\nsensors:\n";
  for (int i = 0; i < sensors; ++i) {
    const double fov = width >= 640 ? 70 : 40;
    y << "  - {name: cam" << i << ", resolution: [" << width << ", " << height << "], fov_deg: " << fov
      << ", depth: radial, range: [0.2, 9.0], pose: {position: [" << pos[i][0] << ", " << pos[i][1] << ", "
      << pos[i][2] << "], look_at: [2.0, 2.0, 0.9]}, noise: {sigma: 0.01, sigma_per_m: 0.005, dropout: 0.002, "
      << "outliers: 0.0005, flying_pixels: true}}\n";
  }
  y << "robot:\n  model: builtin:rx130\n  base: {position: [2.0, 2.0, 0.0]}\n  trajectory:\n"
       "    - {t: 0.0, q: [2.17, 0.25, 0.95, 0.0, 1.94, 0.0]}\n"
       "    - {t: 2.5, q: [1.57, 0.10, 0.95, 0.0, 2.09, 0.0]}\n"
       "    - {t: 5.0, q: [0.97, 0.25, 0.95, 0.0, 1.94, 0.0]}\n"
       "  lookahead: {count: 10, dt: 0.05}\n  safety_margin: 0.25\n";
  y << "objects:\n  - {name: floor, box: {center: [2.0, 2.0, -0.05], size: [8.0, 8.0, 0.1]}}\n"
       "  - {name: fence_n, box: {center: [2.0, 4.3, 1.5], size: [5.0, 0.05, 3.0]}}\n"
       "  - {name: fence_e, box: {center: [4.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}\n"
       "  - {name: fence_w, box: {center: [-0.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}\n"
       "  - {name: fence_s, box: {center: [2.0, -0.3, 1.5], size: [5.0, 0.05, 3.0]}}\n";
  for (int k = 0; k < objects; ++k) y << "  - " << things[k] << "\n";
  y << "engine: {" << (pool > 1 ? "pool: " + std::to_string(pool) + ", " : "")
    << "filters: {mean: true, flying_pixels: true}}\nrun: {frames: 20, rate_hz: 15, seed: 1}\n";
  return y.str();
}

struct Setup {
  Scenario sc;
  std::unique_ptr<Engine> engine;
  bench::RecordedCycles recorded;
};

Scenario scenario_from_text(const std::string& text) {
  const ConfigNode root = ConfigNode::parse(text, "cycle_bench");
  Scenario sc{parse_cell_scenario(root), std::nullopt, {}};
  sc.robot.emplace(load_robot_config(sc.cell.robot));
  sc.engine = make_engine_config(sc.cell, sc.robot);
  return sc;
}

std::unique_ptr<Setup> make_setup(int sensors, int objects, int width, int height, int threads, int pool) {
  const std::string yaml = cell_yaml(sensors, objects, width, height, pool);
  // The cell as a scenario file, to run it with `cellwatch run` (the same frames and engine).
  if (const char* dir = std::getenv("CELLWATCH_BENCH_WRITE_CELLS")) {
    const std::string path = std::string(dir) + "/cell_" + std::to_string(sensors) + "x" + std::to_string(width) + "x" +
                             std::to_string(height) + "_objects" + std::to_string(objects) + "_pool" + std::to_string(pool) +
                             ".yaml";
    std::ofstream(path) << yaml;
  }
  auto s = std::make_unique<Setup>(Setup{scenario_from_text(yaml), {}, {}});
  s->sc.engine.threads = threads;
  // For cost comparisons in one build: zones at the samples only, or no camera integrity.
  if (std::getenv("CELLWATCH_BENCH_SAMPLED_ZONES")) s->sc.engine.swept_zones = false;
  if (std::getenv("CELLWATCH_BENCH_NO_INTEGRITY")) s->sc.engine.integrity.enabled = false;
  s->engine = std::make_unique<Engine>(s->sc.engine);
  s->recorded = bench::record_cycles(s->sc, true);
  return s;
}

// The pixel floor: reads every input pixel of the cycle, writes one byte per pixel.
void pixel_floor(std::span<const SensorFrame> frames, std::vector<unsigned char>& out) {
  size_t k = 0;
  for (const SensorFrame& f : frames)
    for (const float d : f.depth) out[k++] = d > 0;
  benchmark::DoNotOptimize(out.data());
}

double median(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

int bench_cycles() {
  const char* text = std::getenv("CELLWATCH_BENCH_CYCLES");
  const int n = text ? std::atoi(text) : 0;
  return n > 0 ? n : 200;
}

void run_cycles(benchmark::State& state, int sensors, int objects, int width, int height, int threads, int pool = 1) {
  auto setup = make_setup(sensors, objects, width, height, threads, pool);
  Setup& s = *setup;
  const int n = s.recorded.frames();
  std::vector<SensorFrame> inputs(sensors);
  auto cycle = [&](long k) -> const CycleReport& {  // time runs on; frames repeat
    return s.engine->process(s.recorded.cycle(k, s.sc.cell.run.frame_time(static_cast<int>(k)), inputs));
  };
  long k = 0;
  for (; k < 2 * n; ++k) cycle(k);  // warm-up: every buffer at its working size
  StageTimes sum;
  double fused = 0, safe = 0;
  long cycles = 0;
  std::vector<double> totals, floors;
  std::vector<unsigned char> floor_out(static_cast<size_t>(sensors) * static_cast<size_t>(width) * height);
  totals.reserve(1 << 16);  // before counting: the timed loop must not allocate
  floors.reserve(1 << 16);
  const auto allocations0 = testing::allocation_count();
  for (auto _ : state) {
    const CycleReport& r = cycle(k++);
    for (const StageTimes::Step& step : StageTimes::steps) sum.*step.ms += r.stage_ms.*step.ms;
    sum.total += r.stage_ms.total;
    if (totals.size() < totals.capacity()) totals.push_back(r.stage_ms.total);
    fused += r.fused;
    safe += r.safe;
    ++cycles;
    state.PauseTiming();
    const auto t0 = std::chrono::steady_clock::now();
    pixel_floor(inputs, floor_out);
    const double floor_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (floors.size() < floors.capacity()) floors.push_back(floor_ms);
    state.ResumeTiming();
  }
  const auto allocations = testing::allocation_count() - allocations0;
  const double c = static_cast<double>(std::max(cycles, 1L));
  for (const StageTimes::Step& step : StageTimes::steps) state.counters[std::string(step.name) + "_ms"] = sum.*step.ms / c;
  state.counters["total_ms"] = sum.total / c;
  state.counters["fused"] = fused / c;
  state.counters["safe"] = safe / c;
  state.counters["allocs_per_cycle"] = static_cast<double>(allocations) / c;
  // The mean hides the tail that matters beside a robot: median and 99th percentile of the cycle.
  const double floor = median(floors);
  const double mid = median(totals);
  if (!totals.empty()) {
    state.counters["median_ms"] = mid;
    state.counters["p99_ms"] = totals[std::min(totals.size() - 1, totals.size() * 99 / 100)];
  }
  state.counters["floor_ms"] = floor;
  state.counters["cycle_per_floor"] = floor > 0 ? mid / floor : 0;
  state.counters["ns_per_pixel"] = mid * 1e6 / (static_cast<double>(sensors) * width * height);
}

// The paper's Fig. 3, left: 2 sensors 160x120, 0..6 unknown objects.
void BM_PaperObjects(benchmark::State& state) { run_cycles(state, 2, static_cast<int>(state.range(0)), 160, 120, 0); }
BENCHMARK(BM_PaperObjects)->DenseRange(0, 6)->Unit(benchmark::kMillisecond)->Iterations(bench_cycles());
// Fig. 3, right: 1..8 sensors 160x120, 3 unknown objects.
void BM_PaperSensors(benchmark::State& state) { run_cycles(state, static_cast<int>(state.range(0)), 3, 160, 120, 0); }
BENCHMARK(BM_PaperSensors)->DenseRange(1, 8)->Unit(benchmark::kMillisecond)->Iterations(bench_cycles());
// A modern cell: 4 sensors 640x480, 3 unknown objects, on 1 and on all (2) cores.
void BM_Modern(benchmark::State& state) { run_cycles(state, 4, 3, 640, 480, static_cast<int>(state.range(0))); }
BENCHMARK(BM_Modern)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(bench_cycles());
// The same cameras watched in k x k blocks (engine.pool): /k/threads.
void BM_ModernPooled(benchmark::State& state) {
  run_cycles(state, 4, 3, 640, 480, static_cast<int>(state.range(1)), static_cast<int>(state.range(0)));
}
BENCHMARK(BM_ModernPooled)->Args({2, 0})->Args({4, 1})->Args({4, 0})->Unit(benchmark::kMillisecond)->Iterations(bench_cycles());

}  // namespace
}  // namespace cellwatch

BENCHMARK_MAIN();
