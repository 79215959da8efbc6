#include "sensors/cell_simulation.h"

#include <algorithm>
#include <limits>

#include "sensors/noise_model.h"

namespace cellwatch {

CellSimulation::CellSimulation(const CellScenario& scenario)
    : sensors_(scenario.sensors), noise_(scenario.noise), run_(scenario.run), faults_(scenario.faults),
      world_(scenario.objects) {}

void CellSimulation::render_frame(int frame, std::vector<DepthImage>& depth, std::vector<IdImage>& ids, bool noise) {
  const double t = run_.frame_time(frame);
  world_.set_time(t);
  depth.resize(sensors_.size());
  ids.resize(sensors_.size());
  for (size_t i = 0; i < sensors_.size(); ++i) {
    const int s = static_cast<int>(i);
    if (faults_.moved(s, t)) {  // rendered from where the camera is; the calibration stays
      Sensor::Config c = sensors_[i].config();
      c.X_WS = faults_.sensor_pose(s, t, c.X_WS);
      world_.render(Sensor(c), depth[i], ids[i]);
    } else {
      world_.render(sensors_[i], depth[i], ids[i]);
    }
    if (noise) apply_noise(noise_[i], sensors_[i], run_.seed, frame, depth[i], scratch_);
    if (faults_.covered(s, t)) std::fill(depth[i].pixels.begin(), depth[i].pixels.end(), std::numeric_limits<float>::quiet_NaN());
    if (faults_.dropped(s, t)) depth[i].pixels.clear();
  }
}

}  // namespace cellwatch
