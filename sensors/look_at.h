// Camera poses from a position and a target, shared by the scenario loader and the tests.
#pragma once

#include "kernels/pose.h"
#include "kernels/vec3.h"

namespace cellwatch {

// The pose X_WS of a sensor at `position` whose optical axis (+z_S) points at `target` and whose
// image up (-y_S) is the projection of `up` (world +z by default) onto the image plane, so +x_S
// (image right) = normalize(z_S x up). Throws ConfigError when target == position, when `up` is
// zero, or when the sensor looks along `up` (angle below ~0.06 degrees: image up undefined).
Pose look_at(const Vec3& position, const Vec3& target, const Vec3& up = {0, 0, 1});

}  // namespace cellwatch
