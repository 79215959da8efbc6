// A scenario file in simulation with its engine, for the engine's end-to-end tests: one call
// per frame renders every sensor (with or without noise) and runs the cycle.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/scenario.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "tests/support/property.h"

namespace cellwatch::testing {

// A scenario in simulation with its engine: one call per frame.
struct ScenarioRig {
  Scenario sc;
  Engine engine;
  CellSimulation sim;
  std::optional<SimulatedRobot> robot;
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  std::vector<SensorFrame> frames;
  JointConfigurations lookahead;
  std::vector<double> q_reported;

  explicit ScenarioRig(const std::string& file) : sc(load_scenario(source_path(file))), engine(sc.engine), sim(sc.cell) {
    if (sc.robot) robot.emplace(sim, *sc.robot);
  }
  CycleInput input(int frame, bool noise) {
    const double t = sc.cell.run.frame_time(frame);
    sim.render_frame(frame, depth, ids, noise);
    frames.clear();
    for (size_t i = 0; i < depth.size(); ++i) frames.push_back({depth[i].pixels, sim.frame_timestamp(static_cast<int>(i), frame)});
    CycleInput in{t, frames, {}, {}};
    if (sc.robot) {
      q_reported.assign(robot->q().begin(), robot->q().end());
      sim.report_joints(frame, q_reported);  // the scenario's joint faults
      in.q_now = q_reported;
      sc.robot->trajectory.lookahead(t, sc.robot->lookahead, lookahead);
      in.lookahead = {lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof())};
    }
    return in;
  }
  const CycleReport& cycle(int frame, bool noise) { return engine.process(input(frame, noise)); }
};

}  // namespace cellwatch::testing
