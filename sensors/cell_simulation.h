// A scenario's cell in simulation: the objects in a SimulatedWorld and each sensor's noise, frame
// by frame. The robot is not part of it; robot/ attaches its links with one call on world()
// (SimulatedWorld::add_updater after adding its parts to world().scene()).
#pragma once

#include <span>
#include <vector>

#include "sensors/cell_scenario.h"
#include "sensors/image.h"
#include "sensors/simulated_world.h"

namespace cellwatch {

class CellSimulation {
 public:
  explicit CellSimulation(const CellScenario& scenario);

  SimulatedWorld& world() { return world_; }
  const SimulatedWorld& world() const { return world_; }
  const std::vector<Sensor>& sensors() const { return sensors_; }
  const FaultSchedule& faults() const { return faults_; }
  // The timestamp sensor i's frame k carries (late under a delay fault).
  double frame_timestamp(int sensor, int frame) const { return faults_.timestamp(sensor, run_.frame_time(frame)); }
  // The joint state the robot reports at frame k, given the true one (in place; joint faults).
  void report_joints(int frame, std::span<double> q) const { faults_.corrupt_joints(run_.frame_time(frame), q); }

  // Frame k (time run.frame_time(k)) for every sensor: depth in each sensor's convention, with the
  // sensor's noise (seeded by (run.seed, sensor name, k)) unless `noise` is false; ids are ground
  // truth (the noise-free hit). Resizes the vectors to the sensor count; reuses their images.
  // Faults of the scenario apply: a moved camera renders from where it really is, a dropped frame
  // is an empty image, a covered one has no valid pixel.
  void render_frame(int frame, std::vector<DepthImage>& depth, std::vector<IdImage>& ids, bool noise = true);

 private:
  std::vector<Sensor> sensors_;
  std::vector<NoiseConfig> noise_;
  RunConfig run_;
  FaultSchedule faults_;
  SimulatedWorld world_;
  DepthImage scratch_;
};

}  // namespace cellwatch
