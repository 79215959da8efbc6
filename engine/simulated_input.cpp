#include "engine/simulated_input.h"

namespace cellwatch {

SimulatedInput::SimulatedInput(const Scenario& scenario, CellSimulation& sim, const SimulatedRobot* robot)
    : sc_(scenario), sim_(sim), robot_(robot), frames_(scenario.cell.sensors.size()) {}

std::span<const double> SimulatedInput::q_true() const {
  return robot_ ? robot_->q() : std::span<const double>();
}

const CycleInput& SimulatedInput::frame(int k, bool noise) {
  const double t = sc_.cell.run.frame_time(k);
  sim_.render_frame(k, depth_, ids_, noise);
  for (size_t i = 0; i < frames_.size(); ++i) frames_[i] = {depth_[i].pixels, sim_.frame_timestamp(static_cast<int>(i), k)};
  input_ = CycleInput{t, frames_, {}, {}};
  if (robot_ && sc_.robot) {
    q_reported_.assign(robot_->q().begin(), robot_->q().end());
    sim_.report_joints(k, q_reported_);
    input_.q_now = q_reported_;
    sc_.robot->trajectory.lookahead(t, sc_.robot->lookahead, lookahead_);
    if (lookahead_.count() > 0)
      input_.lookahead =
          std::span<const double>(lookahead_[0].data(), static_cast<size_t>(lookahead_.count() * lookahead_.dof()));
  }
  return input_;
}

}  // namespace cellwatch
