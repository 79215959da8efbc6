// Poses in configuration files, one syntax everywhere (sensor poses, calibration files, robot base):
//   {position: [x, y, z], look_at: [x, y, z], up: [x, y, z]}   # camera +z at the target; up
//                                                              # defaults to [0, 0, 1] (sensors/look_at.h)
//   {position: [x, y, z], rpy: [roll, pitch, yaw]}             # radians, R = Rz(yaw) Ry(pitch) Rx(roll)
//   {position: [x, y, z]}                                      # identity rotation
//   {matrix: [[r00, r01, r02, tx], [..], [..], [0, 0, 0, 1]]}   # 4x4 homogeneous (or 16 numbers, row-major)
// All positions in metres, world frame (or the parent frame the caller documents).
#pragma once

#include "kernels/pose.h"
#include "sensors/config_node.h"

namespace cellwatch {

// Reads one of the forms above; throws ConfigError naming the file, key and value for unknown
// keys, mixed forms, a bad last matrix row, a non-orthonormal rotation (error above
// Sensor::kMaxOrthonormalityError) or a degenerate look_at.
Pose read_pose(const ConfigNode& node);

}  // namespace cellwatch
