#include "robot/simulated_robot.h"

namespace cellwatch {

SimulatedRobot::SimulatedRobot(CellSimulation& sim, const RobotConfig& config)
    : config_(config), parts_(*config.model, sim.world().scene(), sim.world().first_free_id()),
      q_(static_cast<size_t>(config.model->dof()), 0.0) {
  sim.world().add_updater([this](double time, RaycastScene& scene) {
    config_.trajectory.sample(time, q_);
    parts_.set_configuration(scene, q_, config_.X_WB);
  });
}

}  // namespace cellwatch
