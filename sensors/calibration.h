// Sensor calibration files (YAML). The intrinsics use the field names of ROS camera_info files
// (camera_calibration_parsers), so such files load directly; cellwatch adds the pose, the depth
// convention and the valid range:
//
//   camera_name: cam0
//   image_width: 160
//   image_height: 120
//   camera_matrix: {rows: 3, cols: 3, data: [fx, 0, cx, 0, fy, cy, 0, 0, 1]}   # or K: [9 numbers]
//   distortion_model: plumb_bob                                                # optional
//   distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}         # or D: [...]; optional
//   rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]} # optional, identity
//   projection_matrix: {rows: 3, cols: 4, data: [...]}                         # optional, ignored
//   depth: radial            # radial | planar (see sensors/sensor.h)
//   range: [0.2, 7.5]        # metres, in the depth convention
//   pose: {matrix: 4x4}      # X_WS, any form of sensors/pose_config.h
//
// cellwatch does not model lens distortion: images must be rectified, so distortion coefficients
// must be absent or all zero and the rectification matrix the identity; otherwise loading fails.
// The camera matrix must have zero skew and last row [0, 0, 1]. (ROS lower-case k, d, r are
// accepted for K, D, R too.)
#pragma once

#include <string>

#include "sensors/config_node.h"
#include "sensors/sensor.h"

namespace cellwatch {

// Reads and validates a calibration (throws ConfigError naming the file, key and value).
Sensor::Config read_calibration(const ConfigNode& root);
Sensor load_calibration(const std::string& path);

// Writes the format above (17 significant digits: an exact round trip).
std::string calibration_yaml(const Sensor& sensor);
void write_calibration(const std::string& path, const Sensor& sensor);

// "radial" / "planar" from a node; throws naming the key otherwise.
DepthKind read_depth_kind(const ConfigNode& node);
// [min, max] from a node (2 numbers, 0 < min < max).
void read_range(const ConfigNode& node, double& min_range, double& max_range);
// Constructs the sensor, re-throwing its validation error prefixed with the node's file and key.
Sensor make_sensor(const Sensor::Config& config, const ConfigNode& node);

}  // namespace cellwatch
