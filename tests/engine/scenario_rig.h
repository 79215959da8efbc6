// A scenario file in simulation with its engine, for the engine's end-to-end tests: one call
// per frame renders every sensor (with or without noise) and runs the cycle.
#pragma once

#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "engine/engine.h"
#include "engine/scenario.h"
#include "engine/simulated_input.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "tests/support/property.h"
#include "tests/support/temp_dir.h"

namespace cellwatch::testing {

// A copy of `file` (relative to the source tree) with `lines` added at the top of its engine
// section, as `name` in the running test's fresh temporary directory (earlier copies of the test
// are removed); its path, or empty when the file has no engine section. For scenarios that name
// no files of their own.
inline std::string scenario_with_engine_lines(const std::string& file, const std::string& lines, const std::string& name) {
  std::ifstream in(source_path(file));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string section = "\nengine:\n";
  const size_t at = yaml.find(section);
  if (at == std::string::npos) return {};
  yaml.insert(at + section.size(), lines);
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path) << yaml;
  return path;
}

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
