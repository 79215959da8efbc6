#include "sensors/look_at.h"

#include "sensors/config_error.h"

namespace cellwatch {

Pose look_at(const Vec3& position, const Vec3& target, const Vec3& up) {
  const Vec3 forward = target - position;
  if (!is_finite(forward) || !is_finite(up)) throw ConfigError("look_at: non-finite position, target or up");
  if (norm(forward) < 1e-9) throw ConfigError("look_at: target equals position");
  if (norm(up) < 1e-9) throw ConfigError("look_at: up vector is zero");
  const Vec3 z = normalized(forward);
  const Vec3 right = cross(z, normalized(up));
  // |right| = sin(angle between the view direction and up).
  if (norm(right) < 1e-3)
    throw ConfigError("look_at: the view direction is (anti)parallel to up, image up is undefined");
  const Vec3 x = normalized(right);
  const Vec3 y = cross(z, x);
  return {Mat3::from_columns(x, y, z), position};
}

}  // namespace cellwatch
