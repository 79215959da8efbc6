// Robot benchmarks: forward kinematics, safety-zone generation for a lookahead of 10 configurations,
// and the RX160's virtual depth image (instance update + render).
//   build/bench/cellwatch_robot_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "robot/model_library.h"
#include "robot/robot_scene.h"
#include "robot/safety_zones.h"
#include "robot/trajectory.h"
#include "sensors/look_at.h"

namespace cellwatch {
namespace {

const RobotModel& model(const char* name) {
  static const RobotModel rx130 = load_builtin_robot("rx130");
  static const RobotModel rx160 = load_builtin_robot("rx160");
  static const RobotModel ur5e = load_builtin_robot("ur5e");
  const std::string n = name;
  return n == "rx130" ? rx130 : n == "rx160" ? rx160 : ur5e;
}

Trajectory sweep(const RobotModel& m) {
  std::vector<double> a(m.dof(), 0.0), b(m.dof(), 0.0);
  for (int j = 0; j < m.dof(); ++j) {
    a[j] = 0.3 * m.movable_joint(j).lower;
    b[j] = 0.3 * m.movable_joint(j).upper;
  }
  return Trajectory({{0.0, a}, {4.0, b}});
}

void BM_LinkPoses(benchmark::State& state, const char* name) {
  const RobotModel& m = model(name);
  std::vector<double> q(m.dof(), 0.3);
  std::vector<Pose> X(m.link_count());
  for (auto _ : state) {
    q[1] += 1e-9;
    m.link_poses(q, Pose::identity(), X);
    benchmark::DoNotOptimize(X.data());
  }
}
BENCHMARK_CAPTURE(BM_LinkPoses, rx130, "rx130");
BENCHMARK_CAPTURE(BM_LinkPoses, rx160, "rx160");
BENCHMARK_CAPTURE(BM_LinkPoses, ur5e, "ur5e");

// One cycle's zones: lookahead of 10 configurations, every geometry link inflated by 5 cm.
void BM_SafetyZones(benchmark::State& state, const char* name, bool polytopes, double simplify = 0) {
  const RobotModel& m = model(name);
  SafetyZoneGenerator gen(m, {.margin = 0.05, .simplify_tolerance = simplify});
  const Trajectory tr = sweep(m);
  JointConfigurations configs;
  SafetyZones zones;
  double t = 0;
  for (auto _ : state) {
    tr.lookahead(t, {10, 0.05}, configs);
    gen.generate(configs, Pose::identity(), zones, polytopes);
    benchmark::DoNotOptimize(zones.X_WL.data());
    t = t > 3.5 ? 0 : t + 0.01;
  }
  size_t vertices = 0;
  for (const auto& z : zones.zones) vertices += z.vertices().size();
  state.counters["zones"] = zones.size();
  state.counters["zone_vertices"] = static_cast<double>(vertices);
}
BENCHMARK_CAPTURE(BM_SafetyZones, rx130, "rx130", true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SafetyZones, rx160, "rx160", true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SafetyZones, ur5e, "ur5e", true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SafetyZones, rx160_poses_only, "rx160", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SafetyZones, rx160_simplified_1cm, "rx160", true, 0.01)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SafetyZones, rx160_simplified_2cm, "rx160", true, 0.02)->Unit(benchmark::kMicrosecond);

// One cycle's swept zones as the paper configuration of cellwatch_cycle_bench has them: the RX130 on
// its trajectory, margin 25 cm, lookahead 10 x 50 ms, a cycle every 1/15 s.
void BM_SweptZonesPaper(benchmark::State& state) {
  const RobotModel& m = model("rx130");
  SafetyZoneGenerator gen(m, {.margin = 0.25});
  const Trajectory tr({{0.0, {2.17, 0.25, 0.95, 0.0, 1.94, 0.0}},
                       {2.5, {1.57, 0.10, 0.95, 0.0, 2.09, 0.0}},
                       {5.0, {0.97, 0.25, 0.95, 0.0, 1.94, 0.0}}});
  JointConfigurations configs;
  SafetyZones zones;
  int frame = 0;
  double hulls = 0, refits = 0;
  for (auto _ : state) {
    tr.lookahead(frame / 15.0, {10, 0.05}, configs);
    benchmark::DoNotOptimize(gen.generate_swept(configs, Pose::identity(), zones));
    hulls += gen.last_swept_hulls();
    refits += gen.last_refitted_hulls();
    frame = frame == 74 ? 0 : frame + 1;  // 5 s of the trajectory
  }
  state.counters["refitted"] = hulls > 0 ? refits / hulls : 0;
  size_t vertices = 0;
  for (const auto& z : zones.zones) vertices += z.vertices().size();
  state.counters["zones"] = zones.size();
  state.counters["zone_vertices"] = static_cast<double>(vertices);
}
BENCHMARK(BM_SweptZonesPaper)->Unit(benchmark::kMicrosecond);

// Optional swept zone of the RX160's forearm between two lookahead configurations 50 ms apart.
void BM_SweptZone(benchmark::State& state) {
  const RobotModel& m = model("rx160");
  SafetyZoneGenerator gen(m, {.margin = 0.05});
  const Trajectory tr = sweep(m);
  JointConfigurations configs;
  tr.lookahead(1.0, {2, 0.05}, configs);
  ConvexPolytope out;
  SweptZoneResult r;
  for (auto _ : state) r = gen.swept_zone(m.link_index("link_4"), configs[0], configs[1], Pose::identity(), out);
  state.counters["samples"] = r.samples;
  state.counters["vertices"] = static_cast<double>(out.vertices().size());
}
BENCHMARK(BM_SweptZone)->Unit(benchmark::kMillisecond);

// Per cycle: move the robot to the next configuration (instance transforms + commit) and render its
// virtual depth image, pulled 3 cm towards the sensor, from a corner of the cell.
void BM_VirtualDepth(benchmark::State& state) {
  const RobotModel& m = model("rx160");
  const int width = static_cast<int>(state.range(0)), height = width * 3 / 4;
  Sensor::Config c;
  c.name = "cam";
  c.width = width;
  c.height = height;
  c.intrinsics = Intrinsics::from_fov(width, height, 60);
  c.min_range = 0.2;
  c.max_range = 7.5;
  c.X_WS = look_at({2.5, -2.5, 2.6}, {0, 0, 1.0});
  const Sensor sensor(c);
  RobotScene scene(m);
  const Trajectory tr = sweep(m);
  std::vector<double> q(m.dof());
  DepthImage depth;
  IdImage ids;
  double t = 0;
  for (auto _ : state) {
    tr.sample(t, q);
    scene.set_configuration(q);
    scene.render(sensor, depth, ids, 0.03);
    benchmark::DoNotOptimize(depth.pixels.data());
    t = t > 3.9 ? 0 : t + 0.05;
  }
  int hits = 0;
  for (const int id : ids.pixels) hits += id != kNoId;
  state.counters["robot_pixels"] = hits;
}
BENCHMARK(BM_VirtualDepth)->Arg(160)->Arg(640)->Unit(benchmark::kMicrosecond);

// Instance updates alone (set_configuration: FK + one transform per part + commit).
void BM_SceneUpdate(benchmark::State& state) {
  const RobotModel& m = model("rx160");
  RobotScene scene(m);
  std::vector<double> q(m.dof(), 0.2);
  for (auto _ : state) {
    q[0] += 1e-6;
    scene.set_configuration(q);
  }
}
BENCHMARK(BM_SceneUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cellwatch

BENCHMARK_MAIN();
