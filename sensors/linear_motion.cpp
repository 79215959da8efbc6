#include "sensors/linear_motion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sensors/config_error.h"

namespace cellwatch {

LinearMotion::LinearMotion(const Vec3& position) : times_{0.0}, positions_{position}, cumulative_{0.0} {}

LinearMotion::LinearMotion(std::vector<double> times, std::vector<Vec3> positions)
    : times_(std::move(times)), positions_(std::move(positions)) {
  if (times_.empty() || times_.size() != positions_.size()) throw ConfigError("motion: needs at least one waypoint");
  for (size_t i = 0; i < times_.size(); ++i) {
    if (!std::isfinite(times_[i]) || !is_finite(positions_[i])) throw ConfigError("motion: non-finite waypoint");
    if (i > 0 && !(times_[i] > times_[i - 1])) {
      std::ostringstream s;
      s << "motion: waypoint times must increase, got " << times_[i] << " after " << times_[i - 1];
      throw ConfigError(s.str());
    }
  }
  cumulative_.assign(times_.size(), 0.0);
  for (size_t i = 1; i < times_.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + norm(positions_[i] - positions_[i - 1]);
}

LinearMotion LinearMotion::along_path(const std::vector<Vec3>& path, double speed, double start) {
  if (path.empty()) throw ConfigError("path: needs at least one point");
  if (!(std::isfinite(speed) && speed > 0)) throw ConfigError("path: speed must be positive");
  std::vector<double> t{start};
  std::vector<Vec3> p{path[0]};
  for (size_t i = 1; i < path.size(); ++i) {
    const double d = norm(path[i] - p.back());
    if (d < 1e-9) continue;
    t.push_back(t.back() + d / speed);
    p.push_back(path[i]);
  }
  return LinearMotion(std::move(t), std::move(p));
}

int LinearMotion::segment(double t) const {
  if (times_.size() < 2) return -1;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const int i = static_cast<int>(it - times_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(times_.size()) - 2);
}

Vec3 LinearMotion::position(double t) const {
  if (times_.empty()) return {};
  if (t <= times_.front()) return positions_.front();
  if (t >= times_.back()) return positions_.back();
  const auto i = static_cast<size_t>(segment(t));
  const double a = (t - times_[i]) / (times_[i + 1] - times_[i]);
  return (1 - a) * positions_[i] + a * positions_[i + 1];
}

Vec3 LinearMotion::velocity(double t) const {
  if (times_.size() < 2 || t < times_.front() || t >= times_.back()) return {};
  const auto i = static_cast<size_t>(segment(t));
  return (positions_[i + 1] - positions_[i]) / (times_[i + 1] - times_[i]);
}

Vec3 LinearMotion::direction(double t) const {
  const int i = segment(t);
  if (i < 0) return {};
  const Vec3 d = positions_[static_cast<size_t>(i) + 1] - positions_[static_cast<size_t>(i)];
  const double n = norm(d);
  return n > 0 ? d / n : Vec3{};
}

double LinearMotion::distance(double t) const {
  if (times_.empty() || t <= times_.front()) return 0;
  if (t >= times_.back()) return cumulative_.back();
  const auto i = static_cast<size_t>(segment(t));
  return cumulative_[i] + norm(position(t) - positions_[i]);
}

}  // namespace cellwatch
