#include "engine/velocity_limit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "sensors/config_error.h"
#include "sensors/number_text.h"

namespace cellwatch {

namespace {
void require(bool ok, const char* key, double value, const char* what) {
  if (!ok) throw ConfigError(std::string("velocity: ") + key + ": " + what + ", got " + number_text(value));
}
}  // namespace

VelocityLimit::VelocityLimit(const Config& c) : config_(c) {
  require(c.stop_distance >= 0, "stop_distance", c.stop_distance, "expected >= 0");
  require(c.full_speed_distance > c.stop_distance && std::isfinite(c.full_speed_distance), "full_speed_distance",
          c.full_speed_distance, "expected a finite value > stop_distance");
  require(c.max_scale_rate > 0, "max_scale_rate", c.max_scale_rate, "expected > 0");
  require(c.max_speed > 0, "max_speed", c.max_speed, "expected > 0");
  require(c.human_speed >= 0, "human_speed", c.human_speed, "expected >= 0");
  require(c.reaction_time >= 0, "reaction_time", c.reaction_time, "expected >= 0");
  require(c.stopping_time >= 0, "stopping_time", c.stopping_time, "expected >= 0");
  require(c.braking_deceleration > 0, "braking_deceleration", c.braking_deceleration, "expected > 0");
  require(c.intrusion_distance >= 0, "intrusion_distance", c.intrusion_distance, "expected >= 0");
  require(c.human_uncertainty >= 0, "human_uncertainty", c.human_uncertainty, "expected >= 0");
  require(c.robot_uncertainty >= 0, "robot_uncertainty", c.robot_uncertainty, "expected >= 0");
}

double VelocityLimit::log_scale(double d) const {
  if (!(d > config_.stop_distance)) return 0;  // also NaN
  if (d >= config_.full_speed_distance) return 1;
  // With stop_distance 0 the map is still defined: ln(d / 0) is +inf, so use a 1 mm floor.
  const double lo = std::max(config_.stop_distance, 1e-3);
  if (d <= lo) return 0;
  return std::clamp(std::log(d / lo) / std::log(config_.full_speed_distance / lo), 0.0, 1.0);
}

double VelocityLimit::ssm_speed(double d) const {
  if (!(d >= 0)) return 0;
  if (std::isinf(d)) return config_.max_speed;
  const Config& c = config_;
  // S_p(v) = v^2/(2a) + v T_r + k <= d with k the speed-independent terms.
  const double k = c.human_speed * (c.reaction_time + c.stopping_time) + c.intrusion_distance + c.human_uncertainty +
                   c.robot_uncertainty;
  const double slack = d - k;
  if (slack <= 0) return 0;
  const double a = c.braking_deceleration, tr = c.reaction_time;
  // Positive root of v^2/(2a) + v T_r - slack = 0.
  const double v = -a * tr + std::sqrt(a * a * tr * tr + 2 * a * slack);
  return std::min(v, c.max_speed);
}

VelocityLimit::Limit VelocityLimit::update(double distance, double dt, bool safe) {
  if (!safe) {
    previous_scale_ = 0;
    return {0, 0, 0};
  }
  const double target = log_scale(distance);
  const double rise = config_.max_scale_rate * std::max(dt, 0.0);
  const double limited = std::min(target, previous_scale_ + rise);
  previous_scale_ = limited;
  const double ssm = ssm_speed(distance);
  return {limited, ssm, std::min(limited, ssm / config_.max_speed)};
}

}  // namespace cellwatch
