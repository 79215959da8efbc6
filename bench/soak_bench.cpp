// Soak: a million cycles of one engine, with faults, watching memory and latency over time.
//   cellwatch_soak_bench [--cycles N] [--window W] [--csv FILE] [SCENARIO]
// The scenario (default scenarios/soak_cell.yaml) is simulated once, faults included (its
// `faults:` section: dropped, late and covered frames, corrupted joint states); the engine then
// replays those frames over and over on a clock that runs on, so the same faults recur every
// run.frames frames for the whole soak. Per window of W cycles (default 10^4) it prints and writes
// the resident memory, the heap allocations per cycle, the median, p99 and largest cycle time, and
// the unsafe cycles by reason; at the end, whether memory stayed flat after the first window.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "bench/recorded_cycles.h"
#include "engine/engine.h"
#include "engine/scenario.h"
#include "tests/kernels/allocation_counter.h"

namespace cellwatch {
namespace {

double resident_mib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

constexpr int kReasons = static_cast<int>(UnsafeReason::robot_mismatch) + 1;

int soak(int argc, char** argv) {
  long cycles = 1000000, window = 10000;
  std::string csv, scenario = std::string(CELLWATCH_SOURCE_DIR) + "/scenarios/soak_cell.yaml";
  for (int a = 1; a < argc; ++a) {
    const std::string_view arg = argv[a];
    const bool has_value = a + 1 < argc;
    if (arg == "--cycles" && has_value) cycles = std::atol(argv[++a]);
    else if (arg == "--window" && has_value) window = std::atol(argv[++a]);
    else if (arg == "--csv" && has_value) csv = argv[++a];
    else if (!arg.empty() && arg[0] != '-') scenario = argv[a];
    else {
      std::fprintf(stderr, "usage: cellwatch_soak_bench [--cycles N] [--window W] [--csv FILE] [SCENARIO]\n");
      return 2;
    }
  }
  if (cycles <= 0 || window <= 0) {
    std::fprintf(stderr, "cellwatch_soak_bench: --cycles and --window must be positive\n");
    return 2;
  }
  Scenario sc = load_scenario(scenario);
  if (!sc.robot) {
    std::fprintf(stderr, "cellwatch_soak_bench: %s has no robot\n", scenario.c_str());
    return 2;
  }
  const bench::RecordedCycles p = bench::record_cycles(sc, true);
  sc.engine.threads = 1;  // one engine on one core: the latency of the cycle itself
  Engine engine(sc.engine);
  const int n = static_cast<int>(sc.cell.sensors.size());
  const int frames = p.frames();
  std::vector<SensorFrame> inputs(static_cast<size_t>(n));

  std::FILE* out = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (!csv.empty() && !out) {
    std::fprintf(stderr, "cellwatch_soak_bench: cannot write %s\n", csv.c_str());
    return 2;
  }
  const char* header = "cycles,resident_mib,allocs_per_cycle,median_ms,p99_ms,max_ms,unsafe";
  if (out) {
    std::fprintf(out, "%s", header);
    for (int r = 1; r < kReasons; ++r) std::fprintf(out, ",%s", to_string(static_cast<UnsafeReason>(r)));
    std::fprintf(out, "\n");
  }
  std::printf("soak of %s: %ld cycles (%d frames with faults, replayed), windows of %ld cycles, 1 thread\n",
              scenario.c_str(), cycles, frames, window);
  std::printf("%10s %10s %8s %9s %9s %9s %7s  unsafe by reason\n", "cycles", "RSS MiB", "allocs", "median ms",
              "p99 ms", "max ms", "unsafe");
  std::vector<double> times;
  times.reserve(static_cast<size_t>(window));
  std::array<long, kReasons> by_reason{};
  double first_rss = 0, max_rss = 0;
  const auto allocs_start = testing::allocation_count();
  auto allocs0 = allocs_start;
  long unsafe = 0;
  for (long k = 0; k < cycles; ++k) {
    const CycleInput in = p.cycle(k, static_cast<double>(k) / sc.cell.run.rate_hz, inputs);
    const auto t0 = std::chrono::steady_clock::now();
    const CycleReport& r = engine.process(in);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!r.safe) ++unsafe, ++by_reason[static_cast<size_t>(r.reason)];
    if ((k + 1) % window != 0 && k + 1 != cycles) continue;
    const double rss = resident_mib();
    const auto allocs = testing::allocation_count();
    const double per_cycle = static_cast<double>(allocs - allocs0) / static_cast<double>(times.size());
    const double median = quantile(times, 0.5), p99 = quantile(times, 0.99);
    const double longest = *std::max_element(times.begin(), times.end());
    std::printf("%10ld %10.1f %8.2f %9.3f %9.3f %9.3f %7ld ", k + 1, rss, per_cycle, median, p99, longest, unsafe);
    for (int q = 1; q < kReasons; ++q)
      if (by_reason[static_cast<size_t>(q)] > 0)
        std::printf(" %s %ld", to_string(static_cast<UnsafeReason>(q)), by_reason[static_cast<size_t>(q)]);
    std::printf("\n");
    std::fflush(stdout);
    if (out) {
      std::fprintf(out, "%ld,%.3f,%.4f,%.4f,%.4f,%.4f,%ld", k + 1, rss, per_cycle, median, p99, longest, unsafe);
      for (int q = 1; q < kReasons; ++q) std::fprintf(out, ",%ld", by_reason[static_cast<size_t>(q)]);
      std::fprintf(out, "\n");
      std::fflush(out);
    }
    if (first_rss == 0) first_rss = rss;
    max_rss = std::max(max_rss, rss);
    times.clear();
    by_reason = {};
    unsafe = 0;
    allocs0 = allocs;
  }
  if (out) std::fclose(out);
  std::printf("resident memory: %.1f MiB after the first window, at most %.1f MiB later (+%.1f MiB); "
              "%.3f heap allocations per cycle over the whole soak\n",
              first_rss, max_rss, max_rss - first_rss,
              static_cast<double>(testing::allocation_count() - allocs_start) / static_cast<double>(cycles));
  return 0;
}

}  // namespace
}  // namespace cellwatch

int main(int argc, char** argv) {
  try {
    return cellwatch::soak(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cellwatch_soak_bench: %s\n", e.what());
    return 1;
  }
}
