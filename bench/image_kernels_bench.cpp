// Image kernels at 160x120 (PMD-class sensor, the paper's) and 640x480: every compiled SIMD target
// and the scalar reference in one run, then a table of speed-ups over the reference, so that
// figures taken on a busy machine stay comparable within a run.
//   cellwatch_image_kernels_bench [--benchmark_filter=REGEX] [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "kernels/depth_filters.h"
#include "kernels/depth_pool.h"
#include "kernels/flying_pixel_resolution.h"
#include "kernels/footprint_dilation.h"
#include "kernels/mask_morphology.h"
#include "kernels/segment_labels.h"
#include "kernels/shadow_interval.h"
#include "kernels/simd_targets.h"

namespace cellwatch {
namespace {

// A sensor 3 m above the floor of a 3 x 3 x 2.5 m clip box looking straight down, radial depth,
// 40 x 30 degree field of view; the scene is the floor plus a table-sized box and a pole, with
// 2 % dropouts and sensor noise.
struct Scene {
  ImageShape shape;
  std::vector<float> dx, dy, dz, factor, depth;
  Vec3 origin{0, 0, 3};
  Aabb box = Aabb::from_min_max({-1.5, -1.5, 0}, {1.5, 1.5, 2.5});
  RayBoxClip clip;
  ShadowIntervals shadow;
  std::vector<std::uint8_t> mask;
  std::vector<std::int32_t> keys;  // a link id per pixel (the table's, else -1)

  PixelRays rays() const { return {dx, dy, dz, factor}; }
};

const Scene& scene(int width, int height) {
  static std::map<int, std::unique_ptr<Scene>> cache;
  auto& slot = cache[width];
  if (slot) return *slot;
  slot = std::make_unique<Scene>();
  Scene& s = *slot;
  s.shape = {width, height};
  std::mt19937_64 rng(width);
  std::normal_distribution<double> noise(0, 0.01);
  std::uniform_real_distribution<double> u(0, 1);
  const double fx = (width / 2.0) / std::tan(20 * std::numbers::pi / 180);
  const double fy = (height / 2.0) / std::tan(15 * std::numbers::pi / 180);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      // Camera looks along world -z; image x = world x, image y = world -y.
      const Vec3 dir = normalized(Vec3{(x + 0.5 - width / 2.0) / fx, -(y + 0.5 - height / 2.0) / fy, -1});
      s.dx.push_back(static_cast<float>(dir.x));
      s.dy.push_back(static_cast<float>(dir.y));
      s.dz.push_back(static_cast<float>(dir.z));
      s.factor.push_back(1.0f);
      double range = 3 / -dir.z;  // floor
      const Vec3 at_table = s.origin + dir * ((3 - 0.8) / -dir.z);
      if (std::fabs(at_table.x - 0.3) < 0.4 && std::fabs(at_table.y + 0.2) < 0.3) range = 2.2 / -dir.z;
      const Vec3 at_pole = s.origin + dir * ((3 - 1.8) / -dir.z);
      if (std::hypot(at_pole.x + 0.5, at_pole.y - 0.4) < 0.12) range = 1.2 / -dir.z;
      s.depth.push_back(u(rng) < 0.02 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(range + noise(rng)));
    }
  }
  if (!clip_rays_to_box(s.rays(), s.origin, s.box, s.clip) ||
      !shadow_intervals(s.rays(), s.origin, s.box, s.depth, ShadowConfig{0.03f, 0.2f, 7.5f, false},
                        s.shadow))
    std::abort();
  for (std::uint8_t c : s.shadow.cls) s.mask.push_back(c != 0);
  for (std::size_t p = 0; p < s.depth.size(); ++p) s.keys.push_back(s.shadow.t_near[p] < 2.5f ? 1 : -1);
  return s;
}

// One kernel call on a scene, in the SIMD version (reference = false) or the scalar reference.
using Kernel = std::function<void(const Scene&, bool reference)>;

std::vector<std::pair<std::string, Kernel>> kernels() {
  return {
      {"depth_mean_3x3",
       [out = std::vector<float>()](const Scene& s, bool ref) mutable {
         const bool ok = ref ? reference::depth_mean_3x3(s.depth, s.shape, {}, out)
                             : depth_mean_3x3(s.depth, s.shape, {}, out);
         benchmark::DoNotOptimize(ok);
       }},
      {"reject_flying_pixels",
       [out = std::vector<float>()](const Scene& s, bool ref) mutable {
         const bool ok = ref ? reference::reject_flying_pixels(s.depth, s.shape, {}, out)
                             : reject_flying_pixels(s.depth, s.shape, {}, out);
         benchmark::DoNotOptimize(ok);
       }},
      {"morphology_open",
       [scratch = std::vector<std::uint8_t>(), out = std::vector<std::uint8_t>()](
           const Scene& s, bool ref) mutable {
         const bool ok = ref ? reference::morphology_3x3(Morphology::kOpen, s.mask, s.shape, scratch, out)
                             : morphology_3x3(Morphology::kOpen, s.mask, s.shape, scratch, out);
         benchmark::DoNotOptimize(ok);
       }},
      {"shadow_intervals_fused",
       [out = ShadowIntervals()](const Scene& s, bool ref) mutable {
         const ShadowConfig config{0.03f, 0.2f, 7.5f, false};
         const bool ok = ref ? reference::shadow_intervals(s.rays(), s.origin, s.box, s.depth, config, out)
                             : shadow_intervals(s.rays(), s.origin, s.box, s.depth, config, out);
         benchmark::DoNotOptimize(ok);
       }},
      {"shadow_intervals_from_clip",
       [out = ShadowIntervals(), clip = RayBoxClip()](const Scene& s, bool ref) mutable {
         // The reference has no split form: it clips and classifies per pixel.
         const ShadowConfig config{0.03f, 0.2f, 7.5f, false};
         const bool ok = ref ? reference::shadow_intervals(s.rays(), s.origin, s.box, s.depth, config, out)
                             : shadow_intervals(s.clip, s.factor, s.depth, config, out);
         benchmark::DoNotOptimize(ok);
       }},
      {"footprint_dilation",
       [out = std::vector<float>()](const Scene& s, bool ref) mutable {
         const bool ok = ref ? reference::dilate_footprints(s.shadow.near_depth, s.shape, out)
                             : dilate_footprints(s.shadow.near_depth, s.shape, out);
         benchmark::DoNotOptimize(ok);
       }},
      {"footprint_dilation_keyed",
       [out = std::vector<float>(), keys_out = std::vector<std::int32_t>()](const Scene& s, bool ref) mutable {
         const bool ok = ref ? reference::dilate_footprints(s.shadow.near_depth, s.keys, s.shape, out, keys_out)
                             : dilate_footprints(s.shadow.near_depth, s.keys, s.shape, out, keys_out);
         benchmark::DoNotOptimize(ok);
       }},
      {"classify_near_depths",
       [out = std::vector<std::uint8_t>()](const Scene& s, bool ref) mutable {
         const bool ok = ref ? reference::classify_near_depths(s.shadow.near_depth, out)
                             : classify_near_depths(s.shadow.near_depth, out);
         benchmark::DoNotOptimize(ok);
       }},
      {"depth_pool_4",
       [pooler = DepthPooler({.block = 4, .min_range = 0.2f, .max_range = 7.5f, .drop_isolated_invalid = true}),
        out = std::vector<float>()](const Scene& s, bool ref) mutable {
         const bool ok = ref ? reference::pool_depth(s.depth, s.shape, pooler.config(), out)
                             : pooler.pool(s.depth, s.shape, out);
         benchmark::DoNotOptimize(ok);
       }},
      {"clip_rays_to_box",
       [out = RayBoxClip()](const Scene& s, bool ref) mutable {
         const bool ok = ref ? reference::clip_rays_to_box(s.rays(), s.origin, s.box, out)
                             : clip_rays_to_box(s.rays(), s.origin, s.box, out);
         benchmark::DoNotOptimize(ok);
       }},
  };
}

// Collects median times to print the speed-up table after the normal console output.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (median || r.run_type == Run::RT_Iteration) times_[r.run_name.function_name] = r.GetAdjustedRealTime();
    }
  }
  void print_ratios(const std::vector<std::string>& variants) const {
    std::printf("\nmicroseconds per image (median) and speed-up over the scalar reference\n");
    std::printf("%-34s", "kernel/size");
    for (const auto& v : variants) std::printf(" %18s", v.c_str());
    std::printf("\n");
    std::map<std::string, bool> rows;
    for (const auto& [name, t] : times_) rows[name.substr(0, name.rfind('/'))] = true;
    for (const auto& [row, unused] : rows) {
      const auto ref = times_.find(row + "/reference");
      std::printf("%-34s", row.c_str());
      for (const auto& v : variants) {
        const auto it = times_.find(row + "/" + v);
        if (it == times_.end()) {
          std::printf(" %18s", "-");
        } else if (ref == times_.end() || v == "reference") {
          std::printf(" %10.1f        ", it->second);
        } else {
          std::printf(" %10.1f (%4.1fx)", it->second, ref->second / it->second);
        }
      }
      std::printf("\n");
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace
}  // namespace cellwatch

constexpr std::pair<int, int> kSizes[] = {{160, 120}, {640, 480}};

int main(int argc, char** argv) {
  using namespace cellwatch;
  benchmark::Initialize(&argc, argv);
  std::vector<std::string> variants;
  const auto targets = simd::available_targets();
  for (std::int64_t t : targets) variants.push_back(simd::target_name(t));
  variants.push_back("reference");
  for (auto& [kernel_name, kernel] : kernels()) {
    for (const auto& [w, h] : kSizes) {
      for (std::size_t v = 0; v < variants.size(); ++v) {
        const std::int64_t target = v < targets.size() ? targets[v] : 0;
        const std::string name = kernel_name + "/" + std::to_string(w) + "x" + std::to_string(h) + "/" + variants[v];
        benchmark::RegisterBenchmark(name.c_str(), [kernel, target, w = w, h = h](benchmark::State& state) {
          const Scene& s = scene(w, h);
          simd::force_target(target);
          auto run = kernel;  // own output buffers, warmed up before timing
          run(s, target == 0);
          for (auto _ : state) run(s, target == 0);
          simd::force_target(0);
          state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.shape.pixels()));
        })->Unit(benchmark::kMicrosecond)->MinTime(0.1)->Repetitions(3)->ReportAggregatesOnly(true);
      }
    }
  }
  // Scalar-only kernels: one column ("reference"), at both sizes.
  const auto scalar = [](const std::string& kernel, auto body) {
    for (const auto& [w, h] : kSizes) {
      const std::string name = kernel + "/" + std::to_string(w) + "x" + std::to_string(h) + "/reference";
      benchmark::RegisterBenchmark(name.c_str(), [body, w = w, h = h](benchmark::State& state) { body(state, scene(w, h)); })
          ->Unit(benchmark::kMicrosecond)
          ->MinTime(0.1)
          ->Repetitions(3)
          ->ReportAggregatesOnly(true);
    }
  };
  scalar("label_segments", [](benchmark::State& state, const Scene& s) {
    Labeller labeller(Labeller::Config{0.05f, 0.01f});
    std::vector<std::int32_t> labels;
    const LabelInputs in{s.shape, s.mask, s.shadow.t_near, s.shadow.cls, {}};
    if (!labeller.label(in, labels)) state.SkipWithError("bad input");
    for (auto _ : state) benchmark::DoNotOptimize(labeller.label(in, labels));
    state.counters["segments"] = static_cast<double>(labeller.segments().size());
  });
  scalar("resolve_flying_pixels", [](benchmark::State& state, const Scene& s) {  // the rejected image copied in each time
    std::vector<float> rejected0, rejected;
    std::vector<std::uint32_t> kept;
    if (!reject_flying_pixels(s.depth, s.shape, {}, rejected0)) state.SkipWithError("bad input");
    for (auto _ : state) {
      rejected = rejected0;
      benchmark::DoNotOptimize(resolve_flying_pixels(s.depth, s.shape, rejected, kept));
    }
    state.counters["kept"] = static_cast<double>(kept.size());
  });
  scalar("pool_nearest_body_4", [](benchmark::State& state, const Scene& s) {
    std::vector<float> depth;
    std::vector<std::int32_t> ids;
    if (!pool_nearest_body(s.depth, s.keys, s.shape, 4, depth, ids)) state.SkipWithError("bad input");
    for (auto _ : state) benchmark::DoNotOptimize(pool_nearest_body(s.depth, s.keys, s.shape, 4, depth, ids));
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.shape.pixels()));
  });
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios(variants);
  benchmark::Shutdown();
  return 0;
}
