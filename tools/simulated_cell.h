// A scenario's cell in simulation with its robot (if it has one) moving along its trajectory: what
// `cellwatch record` and the simulated nodes of `cellwatch publish` render frame by frame.
#pragma once

#include <optional>
#include <string>

#include "robot/robot_config.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_scenario.h"
#include "sensors/cell_simulation.h"

namespace cellwatch::tools {

struct SimulatedCell {
  // Throws ConfigError naming the file, key and value.
  explicit SimulatedCell(const std::string& scenario_path)
      : scenario(load_cell_scenario(scenario_path)), sim(scenario) {
    if (scenario.robot.exists()) {
      robot.emplace(load_robot_config(scenario.robot));
      simulated_robot.emplace(sim, *robot);
    }
  }
  SimulatedCell(const SimulatedCell&) = delete;  // the simulated robot refers to the members
  SimulatedCell& operator=(const SimulatedCell&) = delete;

  const CellScenario scenario;
  CellSimulation sim;
  std::optional<RobotConfig> robot;
  std::optional<SimulatedRobot> simulated_robot;
};

}  // namespace cellwatch::tools
