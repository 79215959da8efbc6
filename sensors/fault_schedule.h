// Faults injected into a simulated cell (the scenario's `faults:` section), read by the simulation
// only: the engine never sees this section, it must notice the faults from what it receives.
//
// faults:
//   - {sensor: cam0, at: 2.0, move: {position: [0.02, 0, 0], rpy: [0, 0, 0.01]}}  # knocked: from t = 2 s on
//   - {sensor: cam1, from: 4.0, to: 4.5, drop: true}     # no frames
//   - {sensor: cam0, from: 5.0, to: 5.5, delay: 0.3}     # frames arrive late (timestamp t - 0.3 s)
//   - {sensor: cam1, from: 6.0, to: 6.5, cover: true}    # lens covered: no valid pixel
//   - {joints: true, from: 7.0, to: 7.2, value: nan}     # the reported joint state is NaN
//   - {joints: true, from: 8.0, to: 8.2, offset: [0.05, 0, 0, 0, 0, 0]}  # reported = true + offset
// A move displaces the camera in its own frame (x right, y down, z along the view; rpy in radians
// about those axes) while its calibration stays the old one; it lasts from `at` (or from/to). A
// fault is active for from <= t < to. Unknown keys, a sensor name not in the file, or a fault with
// none or more than one effect are errors naming the file, key and value.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "kernels/pose.h"
#include "sensors/config_node.h"
#include "sensors/sensor.h"

namespace cellwatch {

class FaultSchedule {
 public:
  enum class Kind { move, drop, delay, cover, joint_value, joint_offset };
  struct Fault {
    Kind kind = Kind::drop;
    int sensor = -1;  // index in the scenario's sensors (-1 for joint faults)
    double from = 0, to = 0;
    Pose X_SM;                   // move: the moved camera's pose in the calibrated camera's frame
    double delay = 0;            // s
    double value = 0;            // joint_value: every joint reports this
    std::vector<double> offset;  // joint_offset: per joint, radians (or metres)
    bool active(double t) const { return from <= t && t < to; }
  };

  FaultSchedule() = default;
  // Throws ConfigError naming the file, key and value. An absent node gives no faults.
  FaultSchedule(const ConfigNode& faults, std::span<const Sensor> sensors);

  std::span<const Fault> faults() const { return faults_; }
  bool empty() const { return faults_.empty(); }

  // Where sensor i really is at time t (its calibrated pose X_WS unless a move is active).
  Pose sensor_pose(int sensor, double t, const Pose& X_WS) const;
  bool moved(int sensor, double t) const;
  bool dropped(int sensor, double t) const { return any(Kind::drop, sensor, t); }
  bool covered(int sensor, double t) const { return any(Kind::cover, sensor, t); }
  // The timestamp sensor i's frame of time t carries (t minus an active delay).
  double timestamp(int sensor, double t) const;
  // The joint state the robot reports at time t, given the true one (in place).
  void corrupt_joints(double t, std::span<double> q) const;

 private:
  bool any(Kind kind, int sensor, double t) const;
  std::vector<Fault> faults_;
};

}  // namespace cellwatch
