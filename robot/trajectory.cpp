#include "robot/trajectory.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "sensors/config_error.h"

namespace cellwatch {

namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

void JointConfigurations::resize(int count, int dof) {
  count_ = count;
  dof_ = dof;
  values_.resize(static_cast<size_t>(count) * static_cast<size_t>(dof));
}

Trajectory::Trajectory(std::vector<Waypoint> waypoints, End end, const std::string& where)
    : waypoints_(std::move(waypoints)), end_(end) {
  if (waypoints_.empty()) throw ConfigError(where + ": needs at least one waypoint");
  dof_ = static_cast<int>(waypoints_.front().q.size());
  for (size_t i = 0; i < waypoints_.size(); ++i) {
    const Waypoint& w = waypoints_[i];
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!std::isfinite(w.t)) throw ConfigError(at + ".t: expected a finite time, got " + number(w.t));
    if (i > 0 && !(w.t > waypoints_[i - 1].t))
      throw ConfigError(at + ".t: " + number(w.t) + " is not after the previous waypoint's time " +
                        number(waypoints_[i - 1].t) + " (times must increase)");
    if (static_cast<int>(w.q.size()) != dof_)
      throw ConfigError(at + ".q: expected " + std::to_string(dof_) + " values like waypoint 0, got " +
                        std::to_string(w.q.size()));
    for (size_t j = 0; j < w.q.size(); ++j)
      if (!std::isfinite(w.q[j]))
        throw ConfigError(at + ".q[" + std::to_string(j) + "]: expected a finite value, got " + number(w.q[j]));
    times_.push_back(w.t);
  }
  if (end_ == End::loop) {
    if (waypoints_.size() < 2) throw ConfigError(where + ": a looping trajectory needs at least two waypoints");
    const auto& first = waypoints_.front().q;
    const auto& last = waypoints_.back().q;
    for (int j = 0; j < dof_; ++j)
      if (std::fabs(first[j] - last[j]) > 1e-9)
        throw ConfigError(where + "[" + std::to_string(waypoints_.size() - 1) + "].q[" + std::to_string(j) +
                          "]: a looping trajectory must end where it starts (" + number(first[j]) + "), got " +
                          number(last[j]));
  }
}

void Trajectory::validate(const RobotModel& model, const std::string& where) const {
  for (size_t i = 0; i < waypoints_.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "].q";
    const auto& q = waypoints_[i].q;
    if (static_cast<int>(q.size()) != model.dof())
      throw ConfigError(at + ": expected " + std::to_string(model.dof()) + " joint values for robot '" +
                        model.name() + "', got " + std::to_string(q.size()));
    const int j = model.first_limit_violation(q);
    if (j >= 0) {
      const Joint& joint = model.movable_joint(j);
      throw ConfigError(at + "[" + std::to_string(j) + "]: joint '" + joint.name + "' = " + number(q[j]) +
                        " is outside its limits [" + number(joint.lower) + ", " + number(joint.upper) + "]");
    }
  }
}

void Trajectory::sample(double t, std::span<double> q) const {
  const double t0 = times_.front(), t1 = times_.back();
  if (end_ == End::loop && t > t1) t = t0 + std::fmod(t - t0, t1 - t0);
  if (!(t > t0)) {  // before the start, and NaN: the first configuration
    std::copy(waypoints_.front().q.begin(), waypoints_.front().q.end(), q.begin());
    return;
  }
  if (t >= t1) {
    std::copy(waypoints_.back().q.begin(), waypoints_.back().q.end(), q.begin());
    return;
  }
  const size_t i = std::upper_bound(times_.begin(), times_.end(), t) - times_.begin();  // times_[i-1] <= t < times_[i]
  const double s = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
  const auto& a = waypoints_[i - 1].q;
  const auto& b = waypoints_[i].q;
  for (int j = 0; j < dof_; ++j) q[j] = a[j] + s * (b[j] - a[j]);
}

void Trajectory::lookahead(double t, const Lookahead& lookahead, JointConfigurations& out) const {
  out.resize(lookahead.count, dof_);
  for (int k = 0; k < lookahead.count; ++k) sample(t + (k + 1) * lookahead.dt, out[k]);
}

}  // namespace cellwatch
