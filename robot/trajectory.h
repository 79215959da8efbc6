// Joint-space trajectories: waypoints (t, q), linear interpolation in time, joint-limit validation,
// and lookahead sampling of the configurations the robot will pass through next.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "robot/robot_model.h"

namespace cellwatch {

struct Waypoint {
  double t = 0;           // s
  std::vector<double> q;  // rad or m, in the model's q order
};

// Future configurations checked per cycle: at t + k * dt for k = 1 .. count.
struct Lookahead {
  int count = 10;
  double dt = 0.05;  // s
};

// `count` configurations of `dof` joint values, stored flat; reused across cycles.
class JointConfigurations {
 public:
  // Allocates only when count * dof exceeds anything held before.
  void resize(int count, int dof);
  int count() const { return count_; }
  int dof() const { return dof_; }
  std::span<const double> operator[](int k) const { return {values_.data() + k * dof_, static_cast<size_t>(dof_)}; }
  std::span<double> operator[](int k) { return {values_.data() + k * dof_, static_cast<size_t>(dof_)}; }

 private:
  int count_ = 0, dof_ = 0;
  std::vector<double> values_;
};

class Trajectory {
 public:
  // After the last waypoint: hold its configuration, or start over at the first waypoint (loop;
  // the first and last configurations must then be equal, so the robot never jumps).
  enum class End { hold, loop };

  // Checks that there is at least one waypoint, every q has the same size, times are finite and
  // strictly increasing, values finite. Throws ConfigError "<where>[i].t: ..." / "<where>[i].q: ...".
  explicit Trajectory(std::vector<Waypoint> waypoints, End end = End::hold, const std::string& where = "trajectory");

  // Throws ConfigError "<where>[i].q[j]: joint '<name>' = <value> is outside its limits [lo, hi]"
  // for the first waypoint value outside the model's limits, or when the sizes differ from dof().
  void validate(const RobotModel& model, const std::string& where = "trajectory") const;

  int dof() const { return dof_; }
  End end() const { return end_; }
  double start_time() const { return times_.front(); }
  double end_time() const { return times_.back(); }
  std::span<const Waypoint> waypoints() const { return waypoints_; }

  // q(t): linear between waypoints; before the first waypoint its configuration; after the last one
  // held (End::hold) or periodic with period end_time() - start_time() (End::loop). Never throws or
  // allocates; q must hold dof() values. Linear interpolation never leaves the limits the waypoints
  // satisfy (the limits are intervals).
  void sample(double t, std::span<double> q) const;
  // q(t + k * dt), k = 1 .. count, into out (resized to count x dof; no allocation once warm).
  void lookahead(double t, const Lookahead& lookahead, JointConfigurations& out) const;

 private:
  std::vector<Waypoint> waypoints_;
  std::vector<double> times_;
  End end_;
  int dof_ = 0;
};

}  // namespace cellwatch
