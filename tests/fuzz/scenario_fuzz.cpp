// The whole scenario loader (engine/scenario.h: cell, sensors, objects, run, live, faults, robot,
// engine) on arbitrary text: a scenario or a ConfigError naming the file. A loaded scenario's
// engine is constructed too (its validation is part of loading: ConfigError, nothing else) and
// runs one cycle at the trajectory's start with every pixel at mid-range, whose report must keep
// its promises (fuzz::check_report). Cells of more than kPixelBudget pixels stop after loading,
// so that one input costs milliseconds (the loader's size limits are tested in the unit tests).
#include <algorithm>
#include <vector>

#include "engine/scenario.h"
#include "tests/fuzz/fuzz_support.h"

namespace {
constexpr long kPixelBudget = 1L << 12;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cellwatch;
  const std::string path = fuzz::write_scratch("cell.yaml", fuzz::as_text(data, size));
  fuzz::expect_config_error([&] {
    Scenario sc = load_scenario(path);
    long pixels = 0;
    for (const Sensor& s : sc.cell.sensors) pixels += s.pixel_count();
    if (pixels > kPixelBudget) return;
    const auto engine = make_engine(sc, path, 1, false);
    std::vector<std::vector<float>> depth;
    std::vector<SensorFrame> frames;
    for (const Sensor& s : sc.cell.sensors)
      depth.emplace_back(static_cast<size_t>(s.pixel_count()), static_cast<float>(0.5 * (s.min_range() + s.max_range())));
    for (const auto& d : depth) frames.push_back({d, 0.0});
    CycleInput in{0.0, frames, {}, {}};
    std::vector<double> q;
    JointConfigurations lookahead;
    if (sc.robot) {
      const double t = sc.robot->trajectory.start_time();
      in.time = t;
      for (SensorFrame& f : frames) f.timestamp = t;
      q.resize(static_cast<size_t>(sc.robot->model->dof()));
      sc.robot->trajectory.sample(t, q);
      in.q_now = q;
      sc.robot->trajectory.lookahead(t, sc.robot->lookahead, lookahead);
      if (lookahead.count() > 0)
        in.lookahead = {lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof())};
    }
    fuzz::check_report(engine->process(in));
  });
  return 0;
}
