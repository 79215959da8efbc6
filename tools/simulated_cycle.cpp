#include "tools/simulated_cycle.h"

#include "sensors/config_error.h"
#include "tools/reading_causes.h"

namespace cellwatch::tools {

SimulatedCycle::SimulatedCycle(const std::string& path, int frame, bool noise) : sc_(load_scenario(path)), frame_(frame) {
  engine_ = make_engine(sc_, path, -1, true);
  if (frame < 0 || frame >= sc_.cell.run.frames)
    throw ConfigError("--frame " + std::to_string(frame) + ": " + path + " has frames 0.." +
                      std::to_string(sc_.cell.run.frames - 1));
  sim_ = std::make_unique<CellSimulation>(sc_.cell);
  if (sc_.robot) {
    robot_.emplace(*sim_, *sc_.robot);
    for (int l = 0; l < sc_.robot->model->link_count(); ++l) link_names_.push_back(sc_.robot->model->link(l).name);
  }
  input_ = std::make_unique<SimulatedInput>(sc_, *sim_, robot_ ? &*robot_ : nullptr);
  const CycleInput& in = input_->frame(frame, noise);
  report_ = engine_->process(in);
  truth_ = std::make_unique<GroundTruth>(sc_.cell, sc_.robot ? &*sc_.robot : nullptr, sc_.engine.known_objects,
                                         engine_->surveilled_space());
  truth_->set_time(in.time, input_->q_true());
  truth_check_ = check_against_truth(*truth_, report_, kinds_, classes_);
  // The engine reads no-reading pixels as such; the simulation tells beyond range from nearer than the minimum.
  ReadingCauses causes(sc_.cell.sensors);
  causes.render(sim_->world().scene());
  causes.refine(report_.collision_explain, *engine_, input_->depth());
  causes.refine(report_.closest_explain, *engine_, input_->depth());
}

}  // namespace cellwatch::tools
