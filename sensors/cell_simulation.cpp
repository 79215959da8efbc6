#include "sensors/cell_simulation.h"

#include "sensors/noise_model.h"

namespace cellwatch {

CellSimulation::CellSimulation(const CellScenario& scenario)
    : sensors_(scenario.sensors), noise_(scenario.noise), run_(scenario.run), world_(scenario.objects) {}

void CellSimulation::render_frame(int frame, std::vector<DepthImage>& depth, std::vector<IdImage>& ids, bool noise) {
  world_.set_time(run_.frame_time(frame));
  depth.resize(sensors_.size());
  ids.resize(sensors_.size());
  for (size_t i = 0; i < sensors_.size(); ++i) {
    world_.render(sensors_[i], depth[i], ids[i]);
    if (noise) apply_noise(noise_[i], sensors_[i], run_.seed, frame, depth[i], scratch_);
  }
}

}  // namespace cellwatch
