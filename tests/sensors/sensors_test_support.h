// Helpers shared by the sensors test suites: error capture, random poses and sensors, and a
// sphere-tracing ray oracle on exact signed distances (independent of RaycastScene's intervals).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "kernels/pose.h"
#include "sensors/config_error.h"
#include "sensors/look_at.h"
#include "sensors/sensor.h"
#include "sensors/shape.h"
#include "tests/support/errors.h"
#include "tests/support/temp_dir.h"

namespace cellwatch::testing {

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline Vec3 uniform_vec3(std::mt19937_64& rng, double lo, double hi) {
  return {uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi)};
}
inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return normalized(Vec3{n(rng), n(rng), n(rng)});
}
inline Mat3 random_rotation(std::mt19937_64& rng) {
  return Mat3::from_axis_angle(random_unit(rng), uniform(rng, -3.14159, 3.14159));
}
inline Pose random_pose(std::mt19937_64& rng, double extent) {
  return {random_rotation(rng), uniform_vec3(rng, -extent, extent)};
}

// A sensor at distance 2..4 m from `target`, looking at it, random roll, random aperture.
inline Sensor random_sensor(std::mt19937_64& rng, DepthKind kind, int width, int height, const Vec3& target = {}) {
  Sensor::Config c;
  c.name = "cam";
  c.width = width;
  c.height = height;
  c.intrinsics = Intrinsics::from_fov(width, height, uniform(rng, 25, 90), uniform(rng, 20, 70));
  // Off-centre principal points too.
  c.intrinsics.cx += uniform(rng, -0.1, 0.1) * width;
  c.intrinsics.cy += uniform(rng, -0.1, 0.1) * height;
  c.depth_kind = kind;
  c.min_range = uniform(rng, 0.1, 0.5);
  c.max_range = uniform(rng, 6, 9);
  const Vec3 position = target + uniform(rng, 2, 4) * random_unit(rng);
  Vec3 up = random_unit(rng);
  if (norm(cross(normalized(target - position), up)) < 0.1) up = cross(normalized(target - position), Vec3{1, 0, 0});
  c.X_WS = look_at(position, target, up);
  return Sensor(c);
}

struct OracleHit {
  bool hit = false;
  double range = 0;  // along the unit ray
  int index = -1;    // which shape
};

// First surface along origin + t * dir (dir unit) for t <= t_max, by sphere tracing the union's
// signed distance (exact distances: steps never overshoot). Origins must be outside every shape.
inline OracleHit sphere_trace(const std::vector<PlacedShape>& shapes, const Vec3& origin, const Vec3& dir,
                              double t_max) {
  OracleHit r;
  double t = 0;
  for (int it = 0; it < 200000 && t <= t_max; ++it) {
    const Vec3 p = origin + t * dir;
    double s = Aabb::kInf;
    int best = -1;
    for (size_t i = 0; i < shapes.size(); ++i) {
      const double si = shapes[i].signed_distance(p);
      if (si < s) {
        s = si;
        best = static_cast<int>(i);
      }
    }
    if (s < 1e-11) {
      r.hit = t <= t_max;
      r.range = t;
      r.index = best;
      return r;
    }
    t += s;
  }
  return r;
}

}  // namespace cellwatch::testing
