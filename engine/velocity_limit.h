// From minimum distance to the speed the robot may keep, two ways:
//  - the paper's logarithmic map from distance to a speed scale in [0, 1], with the rise of the
//    scale limited between cycles (an acceleration limit; falls are immediate);
//  - ISO/TS 15066 speed and separation monitoring: the largest robot speed v whose protective
//    separation distance S_p(v) = v_h (T_r + T_s) + v T_r + v^2 / (2 a_s) + C + Z_d + Z_r does not
//    exceed the minimum distance.
// The limit is the smaller of the two (as a scale of max_speed).
#pragma once

namespace cellwatch {

class VelocityLimit {
 public:
  struct Config {
    // Logarithmic map: scale 0 at or below stop_distance, 1 at or above full_speed_distance.
    double stop_distance = 0.05;       // m
    double full_speed_distance = 1.5;  // m
    double max_scale_rate = 2.0;       // largest rise of the scale per second (1/s)
    double max_speed = 2.0;            // m/s: the robot's speed at scale 1
    // ISO/TS 15066 SSM terms.
    double human_speed = 1.6;         // v_h, m/s (ISO 13855 walking speed)
    double reaction_time = 0.1;       // T_r, s: sensing + processing + controller reaction
    double stopping_time = 0.3;       // T_s, s: robot stopping time (for the human's approach)
    double braking_deceleration = 2.5;  // a_s, m/s^2: S_s(v) = v^2 / (2 a_s)
    double intrusion_distance = 0.1;  // C, m (ISO 13855, from the detection capability)
    double human_uncertainty = 0.0;   // Z_d, m: the obstacle set already holds the sensor noise margin
    double robot_uncertainty = 0.02;  // Z_r, m
  };

  struct Limit {
    double log_scale;      // logarithmic map after the rate limit
    double ssm_speed_mps;  // ISO/TS 15066 speed
    double scale;          // the applied limit: min(log_scale, ssm_speed_mps / max_speed)
  };

  explicit VelocityLimit(const Config& config);  // throws ConfigError on inconsistent values

  // One cycle: `distance` is the minimum distance (m, >= 0; +inf when nothing is near), `dt` the
  // time since the previous cycle. An unsafe cycle gives zero and resets the rate limit.
  Limit update(double distance, double dt, bool safe);
  void reset() { previous_scale_ = 0; }

  // The pure maps, without rate limiting.
  double log_scale(double distance) const;
  double ssm_speed(double distance) const;
  const Config& config() const { return config_; }

 private:
  Config config_;
  double previous_scale_ = 0;  // starts stopped: the first cycles ramp up
};

}  // namespace cellwatch
