// The cell file's `live` section: where `cellwatch serve` and `cellwatch publish` find each
// sensor's depth images and camera_info, the joint states and the reports on DDS (ROS 2 topic
// names), and whether the live cycle runs on every new frame set or at a fixed rate. Every key is
// optional; the defaults are the ROS 2 depth camera drivers' names.
#pragma once

#include <string>
#include <vector>

#include "sensors/config_node.h"
#include "sensors/sensor.h"

namespace cellwatch {

struct SensorTopics {
  std::string image;        // sensor_msgs/Image, default /NAME/depth/image_rect_raw
  std::string camera_info;  // sensor_msgs/CameraInfo, default /NAME/depth/camera_info
};

struct LiveTopics {
  double rate_hz = 0;                          // 0: a cycle on every new frame set
  std::string joint_states = "/joint_states";  // sensor_msgs/JointState
  std::string reports = "/cellwatch";          // PREFIX/report, PREFIX/velocity_scale, PREFIX/safe
  std::vector<SensorTopics> sensors;           // one per sensor, in the cell's order

  // The defaults for these sensors.
  static LiveTopics defaults(const std::vector<Sensor>& sensors);
};

// Reads `live` (which may be absent) for the cell's `sensors`. Throws ConfigError naming the file,
// the key and the value: an unknown key, a sensor the cell does not have, a name that is not a ROS
// topic name (absolute, letters, digits, '_' and '/' separators).
LiveTopics read_live_topics(const ConfigNode& live, const std::vector<Sensor>& sensors);

}  // namespace cellwatch
