// Simulated sensors: rendering the paper cell (scenarios/paper_cell.yaml, frame 330: the worker is
// in the cell) at the PMD's 160x120 and at 640x480, with the ROI restriction and over the full
// image; instance pose updates (the per-cycle cost of moving parts); the noise model.
//   cellwatch_sensors_bench [--benchmark_filter=REGEX]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "sensors/cell_scenario.h"
#include "sensors/cell_simulation.h"
#include "sensors/noise_model.h"
#include "sensors/raycast_scene.h"

namespace cellwatch {
namespace {

const std::string kScenario =
    (std::filesystem::path(__FILE__).parent_path().parent_path() / "scenarios" / "paper_cell.yaml").string();

// The paper cell at frame 330, and cam0 at the requested resolution (same aperture and pose).
struct Cell {
  CellScenario scenario = load_cell_scenario(kScenario);
  CellSimulation sim{scenario};
  Sensor sensor;
  DepthImage depth;
  IdImage ids;

  explicit Cell(int width) : sensor(resized(scenario.sensors[0], width)) {
    sim.world().set_time(scenario.run.frame_time(330));
  }

  static Sensor resized(const Sensor& s, int width) {
    Sensor::Config c = s.config();
    c.width = width;
    c.height = width * 3 / 4;
    c.intrinsics = Intrinsics::from_fov(c.width, c.height, 40, 30.5);
    return Sensor(c);
  }
};

void BM_RenderPaperCell(benchmark::State& state) {
  Cell cell(static_cast<int>(state.range(0)));
  RenderOptions options;
  options.restrict_to_parts = state.range(1) != 0;
  for (auto _ : state) {
    cell.sim.world().scene().render(cell.sensor, cell.depth, cell.ids, options);
    benchmark::DoNotOptimize(cell.depth.pixels.data());
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(cell.sensor.pixel_count()) * state.iterations(),
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderPaperCell)
    ->ArgNames({"width", "roi"})
    ->Args({160, 1})
    ->Args({160, 0})
    ->Args({640, 1})
    ->Args({640, 0})
    ->Unit(benchmark::kMicrosecond);

// Only a small part in view (e.g. one robot link in a virtual depth image): the ROI restriction
// traces a fraction of the image.
void BM_RenderSmallPart(benchmark::State& state) {
  Cell cell(static_cast<int>(state.range(0)));
  RaycastScene scene;
  scene.set_pose(scene.add_box({0.3, 0.3, 0.6}, 1), Pose::translation({2.0, 2.2, 0.9}));
  scene.commit();
  RenderOptions options;
  options.restrict_to_parts = state.range(1) != 0;
  for (auto _ : state) {
    scene.render(cell.sensor, cell.depth, cell.ids, options);
    benchmark::DoNotOptimize(cell.depth.pixels.data());
  }
}
BENCHMARK(BM_RenderSmallPart)
    ->ArgNames({"width", "roi"})
    ->Args({160, 1})
    ->Args({160, 0})
    ->Args({640, 1})
    ->Args({640, 0})
    ->Unit(benchmark::kMicrosecond);

// Moving every part of the paper cell (14 rigid objects and the person's 10 capsules) to a new
// time: poses, instance transforms and the top-level rebuild.
void BM_SetTime(benchmark::State& state) {
  Cell cell(160);
  int frame = 0;
  for (auto _ : state) cell.sim.world().set_time(cell.scenario.run.frame_time(300 + (frame++ % 100)));
  state.counters["parts"] = cell.sim.world().scene().part_count();
}
BENCHMARK(BM_SetTime)->Unit(benchmark::kMicrosecond);

// One part's pose update plus commit: what robot/ pays per link and cycle.
void BM_PoseUpdate(benchmark::State& state) {
  RaycastScene scene;
  const int parts = static_cast<int>(state.range(0));
  for (int i = 0; i < parts; ++i) scene.add_box({0.2, 0.2, 0.5}, i);
  scene.commit();
  double t = 0;
  for (auto _ : state) {
    t += 0.01;
    for (int i = 0; i < parts; ++i) scene.set_pose(i, Pose::from_rpy({0.1 * i, 0, 1}, {0, t, 0}));
    scene.commit();
  }
}
BENCHMARK(BM_PoseUpdate)->Arg(1)->Arg(7)->Arg(30)->Unit(benchmark::kMicrosecond);

void BM_Noise(benchmark::State& state) {
  Cell cell(static_cast<int>(state.range(0)));
  cell.sim.world().render(cell.sensor, cell.depth, cell.ids);
  const DepthImage clean = cell.depth;
  DepthImage scratch;
  int frame = 0;
  for (auto _ : state) {
    cell.depth.pixels.assign(clean.pixels.begin(), clean.pixels.end());
    apply_noise(cell.scenario.noise[0], cell.sensor, 1, frame++, cell.depth, scratch);
    benchmark::DoNotOptimize(cell.depth.pixels.data());
  }
}
BENCHMARK(BM_Noise)->Arg(160)->Arg(640)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cellwatch

BENCHMARK_MAIN();
