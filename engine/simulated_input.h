// The cycle's input from a scenario's simulation: frame k rendered (noise and faults as
// configured), each sensor's timestamp, the joint state the robot reports and its lookahead. What
// `cellwatch run` feeds the engine every cycle, `picture` / `explain` once, the engine's scenario
// tests and the cycle and soak benches (bench/recorded_cycles.h) too: one simulated input.
#pragma once

#include <span>
#include <vector>

#include "engine/engine.h"
#include "engine/scenario.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"

namespace cellwatch {

class SimulatedInput {
 public:
  // `robot` is null without one; all must outlive this object.
  SimulatedInput(const Scenario& scenario, CellSimulation& sim, const SimulatedRobot* robot);

  // Renders frame k and returns the engine's input (valid until the next call).
  const CycleInput& frame(int k, bool noise);
  const CycleInput& input() const { return input_; }  // the last frame's
  double time() const { return input_.time; }
  const std::vector<DepthImage>& depth() const { return depth_; }
  const std::vector<IdImage>& ids() const { return ids_; }
  // The robot's true joint state (the reported one may carry injected faults); empty without a robot.
  std::span<const double> q_true() const;

 private:
  const Scenario& sc_;
  CellSimulation& sim_;
  const SimulatedRobot* robot_;
  std::vector<DepthImage> depth_;
  std::vector<IdImage> ids_;
  std::vector<SensorFrame> frames_;
  std::vector<double> q_reported_;
  JointConfigurations lookahead_;
  CycleInput input_;
};

}  // namespace cellwatch
