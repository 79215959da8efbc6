// The live input of `cellwatch serve`: per sensor the latest depth image and its camera_info from
// DDS (ROS 2 sensor_msgs), and the joint states received so far. Decoding is separate from the
// transport so that what a wrong message does (an unsafe cycle naming the topic, or an error for a
// camera_info that is not the cell's) is tested without DDS.
#pragma once

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "robot/robot_model.h"
#include "sensors/frame_set.h"
#include "sensors/image.h"
#include "sensors/joint_log.h"
#include "sensors/live_topics.h"
#include "sensors/sensor.h"
#include "tools/ros_dds.h"

namespace cellwatch::tools {

// One sensor's latest frame as it arrived.
struct LiveFrame {
  DepthImage depth;
  double stamp = -INFINITY;  // s; -inf: nothing yet
  FrameStatus status = FrameStatus::missing;
  std::string problem;       // what is wrong with it, naming the sensor and the topic
};

// The image `m` for `sensor` into `f`: 32FC1 (metres) or 16UC1 (millimetres, 0 invalid), of the
// sensor's size; anything else leaves `f` unreadable or wrong_size with its problem.
void decode_image(const sensor_msgs_msg_dds__Image_& m, const Sensor& sensor, const std::string& topic, LiveFrame& f);

// Throws ConfigError naming the sensor and the topic when `m` is not the sensor's calibration.
void check_camera_info(const sensor_msgs_msg_dds__CameraInfo_& m, const Sensor& sensor, const std::string& topic);

class LiveInput {
 public:
  // Subscribes on `node`; `robot` may be null (no joint states then).
  LiveInput(RosNode& node, std::span<const Sensor> sensors, const LiveTopics& topics, const RobotModel* robot);

  // Takes every sample that has come; true when at least one image came.
  bool poll();

  const LiveFrame& frame(size_t i) const { return frames_[i]; }
  size_t sensor_count() const { return frames_.size(); }
  // Newest and oldest of the sensors' latest frame times (-inf when one has none).
  double newest() const;
  double oldest() const;
  // The time of the newest joint state (-inf before the first).
  double joint_time() const;
  // q at time t from the joint states so far (tools/recorded_input.h's joint_state_at); false with
  // `problem` set when there is none or it is stale.
  bool joint_state_at(double t, double max_age, std::span<double> q, std::string& problem) const;

 private:
  std::span<const Sensor> sensors_;
  LiveTopics topics_;
  const RobotModel* robot_;
  std::vector<dds_entity_t> image_readers_, info_readers_;
  dds_entity_t joint_reader_ = 0;
  std::vector<LiveFrame> frames_;
  std::optional<JointLog> joints_;
  std::vector<int> columns_;
  std::vector<double> values_;
};

}  // namespace cellwatch::tools
