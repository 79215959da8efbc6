// A point moving along waypoints, linear in time between them and held before the first and after
// the last (the `motion` of scenario objects, and a walking person's path).
#pragma once

#include <vector>

#include "kernels/vec3.h"

namespace cellwatch {

class LinearMotion {
 public:
  LinearMotion() = default;
  // A point at rest.
  explicit LinearMotion(const Vec3& position);
  // Waypoints with strictly increasing times. Throws ConfigError when they are empty, not
  // increasing or not finite.
  LinearMotion(std::vector<double> times, std::vector<Vec3> positions);
  // Waypoints along a polyline walked at constant `speed` (m/s) starting at time `start`; repeated
  // points are dropped. Throws ConfigError for an empty path or a non-positive speed.
  static LinearMotion along_path(const std::vector<Vec3>& path, double speed, double start);

  Vec3 position(double t) const;
  // Velocity (m/s) at t: zero while held; at a waypoint, that of the segment after it.
  Vec3 velocity(double t) const;
  // Direction of the segment in use at t (before the first / after the last waypoint: of the first /
  // last segment); zero when the motion is a single point.
  Vec3 direction(double t) const;
  // Distance travelled along the waypoints up to time t.
  double distance(double t) const;

  const std::vector<double>& times() const { return times_; }
  const std::vector<Vec3>& positions() const { return positions_; }

 private:
  // Index of the segment [i, i+1] in use at t (clamped to the first / last segment), -1 if none.
  int segment(double t) const;

  std::vector<double> times_;
  std::vector<Vec3> positions_;
  std::vector<double> cumulative_;  // distance at each waypoint
};

}  // namespace cellwatch
