// A scenario file in simulation with its engine, for the engine's end-to-end tests: one call
// per frame renders every sensor (with or without noise) and runs the cycle.
#pragma once

#include <optional>
#include <string>

#include "engine/engine.h"
#include "engine/scenario.h"
#include "engine/simulated_input.h"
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
  SimulatedInput simulated;

  // `file` relative to the source tree, or absolute (a test's own copy).
  explicit ScenarioRig(const std::string& file)
      : sc(load_scenario(file.starts_with('/') ? file : source_path(file))), engine(sc.engine), sim(sc.cell), robot(sc.robot ? std::optional<SimulatedRobot>(std::in_place, sim, *sc.robot) : std::nullopt),
        simulated(sc, sim, robot ? &*robot : nullptr) {}
  // Frame `frame` rendered, with the scenario's faults (valid until the next call).
  const CycleInput& input(int frame, bool noise) { return simulated.frame(frame, noise); }
  const std::vector<DepthImage>& depth() const { return simulated.depth(); }
  const CycleReport& cycle(int frame, bool noise) { return engine.process(input(frame, noise)); }
};

}  // namespace cellwatch::testing
