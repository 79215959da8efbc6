// Per-call times of the geometry kernels: hull, intersection, distance, overlap, penetration.
//   build/bench/cellwatch_kernels_bench [--benchmark_filter=...]
// Each benchmark cycles through a fixed set of random inputs, so times are averages over shapes.
#include <benchmark/benchmark.h>

#include <vector>

#include "kernels/convex_hull.h"
#include "kernels/distance.h"
#include "kernels/intersect.h"
#include "kernels/quick_hull.h"
#include "tests/kernels/random_polytopes.h"

namespace cellwatch {
namespace {

constexpr int kSets = 16;

enum class Cloud { cube, sphere };

// qhull (convex_hull) or the own hull (QuickHull, reused as on the cycle's path).
void BM_ConvexHull(benchmark::State& state, Cloud cloud, bool own) {
  testing::Rng rng(1);
  const int n = static_cast<int>(state.range(0));
  std::vector<std::vector<Vec3>> sets;
  for (int i = 0; i < kSets; ++i) {
    sets.push_back(cloud == Cloud::cube ? testing::cube_cloud(rng, n, {}, 0.5) : testing::sphere_cloud(rng, n, {}, 0.5));
  }
  ConvexPolytope out;
  QuickHull quick;
  double vertices = 0;
  int i = 0;
  for (auto _ : state) {
    const auto& points = sets[i++ % kSets];
    if (own)
      quick.build(points, out);
    else
      convex_hull(points, out);
    vertices += out.vertices().size();
    benchmark::DoNotOptimize(out.vertices().data());
  }
  state.counters["hull_vertices"] = vertices / state.iterations();
}
BENCHMARK_CAPTURE(BM_ConvexHull, cube, Cloud::cube, false)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ConvexHull, sphere, Cloud::sphere, false)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ConvexHull, own_cube, Cloud::cube, true)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ConvexHull, own_sphere, Cloud::sphere, true)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

// Pairs of ~100-vertex sphere-like hulls of radius 1; b's centre at `offset` in a random direction.
struct Pairs {
  std::vector<ConvexPolytope> a, b;
};
Pairs hull_pairs(int points, double offset) {
  testing::Rng rng(2);
  Pairs p;
  for (int i = 0; i < kSets; ++i) {
    p.a.push_back(testing::hull_of(testing::sphere_cloud(rng, points, {}, 1)));
    p.b.push_back(testing::hull_of(testing::sphere_cloud(rng, points, offset * testing::uniform_on_sphere(rng), 1)));
  }
  return p;
}
Pairs box_pairs(double offset) {
  testing::Rng rng(3);
  Pairs p;
  for (int i = 0; i < kSets; ++i) {
    p.a.push_back(ConvexPolytope::box(Pose{testing::random_rotation(rng), {}}, {1, 0.8, 0.6}));
    p.b.push_back(ConvexPolytope::box(Pose{testing::random_rotation(rng), offset * testing::uniform_on_sphere(rng)}, {1, 0.8, 0.6}));
  }
  return p;
}

void BM_Intersect(benchmark::State& state, double offset) {
  const Pairs p = hull_pairs(100, offset);
  PolytopeClipper clipper;
  ConvexPolytope out;
  double hits = 0, vertices = 0;
  int i = 0;
  for (auto _ : state) {
    const int k = i++ % kSets;
    hits += clipper.intersect(p.a[k], p.b[k], out);
    vertices += out.vertices().size();
    benchmark::DoNotOptimize(out.vertices().data());
  }
  state.counters["nonempty"] = hits / state.iterations();
  state.counters["out_vertices"] = vertices / state.iterations();
  state.counters["in_vertices"] = static_cast<double>(p.a[0].vertices().size());
}
// Overlapping (centres 0.8 apart), and disjoint with overlapping bounding boxes (2.1 apart).
BENCHMARK_CAPTURE(BM_Intersect, hull100_overlapping, 0.8)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Intersect, hull100_disjoint, 2.1)->Unit(benchmark::kMicrosecond);

template <typename F>
void run_pairs(benchmark::State& state, const Pairs& p, F&& f) {
  int i = 0;
  double sum = 0;
  for (auto _ : state) {
    const int k = i++ % kSets;
    sum += f(p.a[k], p.b[k]);
  }
  benchmark::DoNotOptimize(sum);
}

void BM_Distance(benchmark::State& state, bool boxes) {
  const Pairs p = boxes ? box_pairs(2.5) : hull_pairs(100, 2.5);
  run_pairs(state, p, [](const ConvexPolytope& a, const ConvexPolytope& b) { return distance(a, b).distance; });
}
BENCHMARK_CAPTURE(BM_Distance, box8_separated, true);
BENCHMARK_CAPTURE(BM_Distance, hull100_separated, false);

void BM_Overlap(benchmark::State& state, bool boxes, double offset) {
  const Pairs p = boxes ? box_pairs(offset) : hull_pairs(100, offset);
  run_pairs(state, p, [](const ConvexPolytope& a, const ConvexPolytope& b) {
    return static_cast<double>(overlap(a, b) == OverlapStatus::overlapping);
  });
}
BENCHMARK_CAPTURE(BM_Overlap, box8_overlapping, true, 0.5);
BENCHMARK_CAPTURE(BM_Overlap, box8_disjoint, true, 2.5);
BENCHMARK_CAPTURE(BM_Overlap, hull100_overlapping, false, 0.8);
BENCHMARK_CAPTURE(BM_Overlap, hull100_disjoint, false, 2.5);

void BM_Penetration(benchmark::State& state, bool boxes) {
  const Pairs p = boxes ? box_pairs(0.5) : hull_pairs(100, 0.8);
  run_pairs(state, p, [](const ConvexPolytope& a, const ConvexPolytope& b) { return penetration(a, b).depth; });
}
BENCHMARK_CAPTURE(BM_Penetration, box8, true);
BENCHMARK_CAPTURE(BM_Penetration, hull100, false);

}  // namespace
}  // namespace cellwatch

BENCHMARK_MAIN();
