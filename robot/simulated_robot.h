// The robot as a part of a simulated cell: its links join the simulation's scene (ids after the
// objects') and follow its trajectory, so simulated frames show the robot where it is at that
// frame's time. One place for this, used by `cellwatch render`, `cellwatch run`, tests and benches.
#pragma once

#include <span>
#include <vector>

#include "robot/robot_config.h"
#include "robot/robot_scene.h"
#include "sensors/cell_simulation.h"

namespace cellwatch {

class SimulatedRobot {
 public:
  // Adds the links to sim.world().scene() and registers the update; `config` and `sim` must
  // outlive this object.
  SimulatedRobot(CellSimulation& sim, const RobotConfig& config);
  SimulatedRobot(const SimulatedRobot&) = delete;
  SimulatedRobot& operator=(const SimulatedRobot&) = delete;

  const RobotParts& parts() const { return parts_; }
  // The configuration of the last simulated time.
  std::span<const double> q() const { return q_; }

 private:
  const RobotConfig& config_;
  RobotParts parts_;
  std::vector<double> q_;
};

}  // namespace cellwatch
