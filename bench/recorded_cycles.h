// A scenario's frames simulated once (engine/simulated_input.h: noise and injected faults as
// configured) and replayed on a clock that runs on, so that a bench times Engine::process alone,
// without rendering in its loop. Shared by the cycle bench and the soak.
#pragma once

#include <optional>
#include <vector>

#include "engine/engine.h"
#include "engine/scenario.h"
#include "engine/simulated_input.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"

namespace cellwatch::bench {

struct RecordedCycles {
  std::vector<std::vector<std::vector<float>>> depth;  // [frame][sensor]; empty when dropped
  std::vector<std::vector<double>> stamp_offset;       // [frame][sensor]: timestamp - frame time
  std::vector<std::vector<double>> q, lookahead;       // reported joint state, flat lookahead

  int frames() const { return static_cast<int>(depth.size()); }
  // Cycle k at time t: frame k mod frames(), each timestamp as far from t as it was from its
  // frame's time. `buffer`: the caller's, one per sensor (the input points into it and into this).
  CycleInput cycle(long k, double t, std::vector<SensorFrame>& buffer) const {
    const size_t f = static_cast<size_t>(k % frames());
    buffer.resize(depth[f].size());
    for (size_t i = 0; i < buffer.size(); ++i) buffer[i] = {depth[f][i], t + stamp_offset[f][i]};
    return {t, buffer, q[f], lookahead[f]};
  }
};

// The scenario's run.frames frames.
inline RecordedCycles record_cycles(const Scenario& sc, bool noise) {
  CellSimulation sim(sc.cell);
  std::optional<SimulatedRobot> robot;
  if (sc.robot) robot.emplace(sim, *sc.robot);
  SimulatedInput input(sc, sim, robot ? &*robot : nullptr);
  RecordedCycles r;
  for (int k = 0; k < sc.cell.run.frames; ++k) {
    const CycleInput& in = input.frame(k, noise);
    auto& depth = r.depth.emplace_back();
    auto& offset = r.stamp_offset.emplace_back();
    for (const SensorFrame& f : in.frames) {
      depth.emplace_back(f.depth.begin(), f.depth.end());
      offset.push_back(f.timestamp - in.time);
    }
    r.q.emplace_back(in.q_now.begin(), in.q_now.end());
    r.lookahead.emplace_back(in.lookahead.begin(), in.lookahead.end());
  }
  return r;
}

}  // namespace cellwatch::bench
