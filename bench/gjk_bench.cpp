// Each GJK variant's time per polytope pair, in one run, on the pairs the distance stage really
// sees (every safety zone against every fused object that is not the robot itself, over frames of
// scenarios/paper_cell.yaml and scenarios/eight_sensors.yaml) and on the kernels bench's random
// pairs. The variants:
//   distance   cellwatch's distance(): the own GJK with its separating-axis certificate (the product)
//   own_gjk    the own GJK run alone (detail::own_gjk: no certificate, no polish)
//   ccd_gjk    libccd's GJK intersection test (ccdGJKIntersect; a yes/no answer, no distance;
//              testing::ccd_gjk_intersect)
//   ccd+dist   libccd's test, then distance() where it says "no intersection" (the stack before
//              December 2026 ran libccd's test in front of the own GJK)
//   fcl_gjk    FCL's GJK distance (the tests' oracle, tests/kernels/fcl_oracle.h; stops early on
//              aligned boxes, has no certificate)
// Rounds alternate the variants, so a loaded machine slows them alike; the median round counts.
//   build/bench/cellwatch_gjk_bench [frames per scenario, default 60] [rounds, default 5]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "engine/scenario.h"
#include "kernels/distance.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "tests/kernels/fcl_oracle.h"
#include "tests/kernels/random_polytopes.h"

namespace cellwatch {
namespace {

struct PairSet {
  std::string name;
  std::vector<ConvexPolytope> a, b;
  int overlapping = 0;  // by distance()
  double vertices = 0;  // mean vertices per polytope
};

void count(PairSet& s) {
  double v = 0;
  for (size_t i = 0; i < s.a.size(); ++i) {
    s.overlapping += distance(s.a[i], s.b[i]).status == DistanceStatus::overlapping;
    v += static_cast<double>(s.a[i].vertices().size() + s.b[i].vertices().size());
  }
  s.vertices = s.a.empty() ? 0 : v / (2.0 * static_cast<double>(s.a.size()));
}

// The engine on `frames` frames spread over the scenario's run; every zone x fused object pair.
PairSet scenario_pairs(const std::string& name, int frames) {
  Scenario sc = load_scenario(std::string(CELLWATCH_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  sc.engine.threads = 1;
  Engine engine(sc.engine);
  CellSimulation sim(sc.cell);
  SimulatedRobot robot(sim, *sc.robot);
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  JointConfigurations la;
  std::vector<SensorFrame> inputs;
  PairSet s{name, {}, {}};
  const int total = sc.cell.run.frames;
  for (int f = 0; f < frames; ++f) {
    const int k = static_cast<int>(static_cast<long>(f) * total / frames);
    const double t = sc.cell.run.frame_time(k);
    sim.render_frame(k, depth, ids, true);
    inputs.clear();
    for (const DepthImage& d : depth) inputs.push_back({d.pixels, t});
    sc.robot->trajectory.lookahead(t, sc.robot->lookahead, la);
    const std::vector<double> q(robot.q().begin(), robot.q().end());
    const CycleReport& r = engine.process({t, inputs, q, {la[0].data(), static_cast<size_t>(la.count()) * static_cast<size_t>(la.dof())}});
    for (const ConvexPolytope& zone : r.safety_zones) {
      for (size_t j = 0; j < r.fused_objects.size(); ++j) {
        if (j < r.robot_piece.size() && r.robot_piece[j]) continue;
        s.a.push_back(zone);
        s.b.push_back(r.fused_objects[j].polytope);
      }
    }
  }
  count(s);
  return s;
}

// The kernels bench's pairs (bench/kernels_bench.cpp): rotated 1 x 0.8 x 0.6 boxes and hulls of
// 100 points on unit spheres, centres `offset` apart.
PairSet random_pairs(const std::string& name, bool boxes, double offset) {
  testing::Rng rng(boxes ? 3 : 2);
  PairSet s{name, {}, {}};
  for (int i = 0; i < 64; ++i) {
    if (boxes) {
      s.a.push_back(ConvexPolytope::box(Pose{testing::random_rotation(rng), {}}, {1, 0.8, 0.6}));
      s.b.push_back(ConvexPolytope::box(Pose{testing::random_rotation(rng), offset * testing::uniform_on_sphere(rng)}, {1, 0.8, 0.6}));
    } else {
      s.a.push_back(testing::hull_of(testing::sphere_cloud(rng, 100, {}, 1)));
      s.b.push_back(testing::hull_of(testing::sphere_cloud(rng, 100, offset * testing::uniform_on_sphere(rng), 1)));
    }
  }
  count(s);
  return s;
}

struct Variant {
  const char* name;
  std::function<double(const ConvexPolytope&, const ConvexPolytope&)> run;
};

}  // namespace
}  // namespace cellwatch

int main(int argc, char** argv) {
  using namespace cellwatch;
  const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 60;
  const int rounds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  std::vector<PairSet> sets;
  sets.push_back(scenario_pairs("paper_cell", frames));
  sets.push_back(scenario_pairs("eight_sensors", frames));
  sets.push_back(random_pairs("bench box8 separated", true, 2.5));
  sets.push_back(random_pairs("bench box8 overlapping", true, 0.5));
  sets.push_back(random_pairs("bench hull100 separated", false, 2.5));
  sets.push_back(random_pairs("bench hull100 overlapping", false, 0.8));
  const Variant variants[] = {
      {"distance", [](const ConvexPolytope& a, const ConvexPolytope& b) { return distance(a, b).distance; }},
      {"own_gjk", [](const ConvexPolytope& a, const ConvexPolytope& b) { return detail::own_gjk(a, b).distance; }},
      {"ccd_gjk", [](const ConvexPolytope& a, const ConvexPolytope& b) { return testing::ccd_gjk_intersect(a, b) ? 0.0 : 1.0; }},
      {"ccd+dist",
       [](const ConvexPolytope& a, const ConvexPolytope& b) { return testing::ccd_gjk_intersect(a, b) ? 0.0 : distance(a, b).distance; }},
      {"fcl_gjk", [](const ConvexPolytope& a, const ConvexPolytope& b) { return testing::fcl_gjk_distance(a, b).distance; }},
  };
  std::printf("GJK variants, microseconds per pair (CPU time, median of %d rounds; %d frames per scenario)\n", rounds,
              frames);
  std::printf("%-26s %7s %6s %6s", "pairs", "count", "overl.", "verts");
  for (const Variant& v : variants) std::printf(" %9s", v.name);
  std::printf("\n");
  double sink = 0;
  for (const PairSet& s : sets) {
    std::vector<std::vector<double>> times(std::size(variants));
    for (int r = 0; r < rounds; ++r) {
      for (size_t v = 0; v < std::size(variants); ++v) {
        const std::clock_t t0 = std::clock();
        for (size_t i = 0; i < s.a.size(); ++i) sink += variants[v].run(s.a[i], s.b[i]);
        const double us = 1e6 * static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
        times[v].push_back(us / static_cast<double>(std::max<size_t>(s.a.size(), 1)));
      }
    }
    std::printf("%-26s %7zu %6d %6.1f", s.name.c_str(), s.a.size(), s.overlapping, s.vertices);
    for (auto& t : times) {
      std::sort(t.begin(), t.end());
      std::printf(" %9.3f", t[t.size() / 2]);
    }
    std::printf("\n");
  }
  std::printf("(checksum %g)\n", sink);
  return 0;
}
