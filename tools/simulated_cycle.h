// One cycle of a scenario in simulation, with everything `picture` and `explain` look at: the
// engine (its labels and hulls of that cycle), the frame's depth and ground-truth ids, the report
// with its explanations refined by the simulation (no-reading pixels beyond the range or nearer
// than the minimum), and each fused object's class (ObjectClass) by ground truth.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/ground_truth.h"
#include "engine/scenario.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "tools/cycle_log.h"
#include "tools/object_class.h"
#include "engine/simulated_input.h"

namespace cellwatch::tools {

class SimulatedCycle {
 public:
  // Throws ConfigError naming the file (a bad scenario) or the option (`--frame` out of range).
  SimulatedCycle(const std::string& scenario_path, int frame, bool noise);
  SimulatedCycle(const SimulatedCycle&) = delete;  // the members refer to each other
  SimulatedCycle& operator=(const SimulatedCycle&) = delete;

  const Scenario& scenario() const { return sc_; }
  const Engine& engine() const { return *engine_; }
  Engine& engine() { return *engine_; }
  int frame() const { return frame_; }
  double time() const { return input_->time(); }
  const std::vector<DepthImage>& depth() const { return input_->depth(); }
  const CycleReport& report() const { return report_; }  // explanations refined
  const std::vector<ObjectClass>& classes() const { return classes_; }
  const TruthCheck& truth() const { return truth_check_; }
  // The robot's link names by index (empty without a robot).
  const std::vector<std::string>& link_names() const { return link_names_; }

 private:
  Scenario sc_;
  std::unique_ptr<Engine> engine_;
  std::unique_ptr<CellSimulation> sim_;
  std::optional<SimulatedRobot> robot_;
  std::unique_ptr<SimulatedInput> input_;
  std::unique_ptr<GroundTruth> truth_;
  int frame_ = 0;
  CycleReport report_;
  std::vector<GroundTruth::Kind> kinds_;
  std::vector<ObjectClass> classes_;
  TruthCheck truth_check_;
  std::vector<std::string> link_names_;
};

}  // namespace cellwatch::tools
