#include "tools/live_input.h"

#include <algorithm>
#include <cstring>

#include "sensors/config_error.h"
#include "sensors/image_io.h"
#include "sensors/number_text.h"
#include "tools/recorded_input.h"
#include "tools/recording.h"

namespace cellwatch::tools {

void decode_image(const sensor_msgs_msg_dds__Image_& m, const Sensor& sensor, const std::string& topic, LiveFrame& f) {
  f.stamp = seconds(m.header_.stamp_);
  const std::string encoding = m.encoding_ ? m.encoding_ : "";
  const int bpp = encoding == "32FC1" ? 4 : encoding == "16UC1" ? 2 : 0;
  auto bad = [&](FrameStatus s, const std::string& why) {
    f.status = s;
    f.problem = "sensor " + sensor.name() + ": frame on " + topic + ": " + why;
  };
  if (bpp == 0) return bad(FrameStatus::unreadable, "encoding '" + encoding + "' (expected 32FC1 or 16UC1)");
  if (m.is_bigendian_) return bad(FrameStatus::unreadable, "big-endian data");
  if (static_cast<int>(m.width_) != sensor.width() || static_cast<int>(m.height_) != sensor.height())
    return bad(FrameStatus::wrong_size, "image is " + std::to_string(m.width_) + "x" + std::to_string(m.height_) +
                                            ", sensor '" + sensor.name() + "' is " + std::to_string(sensor.width()) +
                                            "x" + std::to_string(sensor.height()));
  if (m.step_ < m.width_ * static_cast<uint32_t>(bpp) ||
      m.data_._length < static_cast<uint64_t>(m.step_) * m.height_)
    return bad(FrameStatus::unreadable, "step " + std::to_string(m.step_) + " and " +
                                            std::to_string(m.data_._length) + " bytes do not hold the image");
  f.depth.resize(sensor.width(), sensor.height(), kInvalidDepth);
  for (int v = 0; v < sensor.height(); ++v) {
    const uint8_t* row = m.data_._buffer + static_cast<size_t>(v) * m.step_;
    float* out = f.depth.row(v);
    if (bpp == 4) {
      std::memcpy(out, row, static_cast<size_t>(sensor.width()) * 4);
    } else {
      for (int u = 0; u < sensor.width(); ++u) {
        uint16_t mm;
        std::memcpy(&mm, row + 2 * u, 2);
        out[u] = depth_metres(mm);
      }
    }
  }
  f.status = FrameStatus::ok;
  f.problem.clear();
}

void check_camera_info(const sensor_msgs_msg_dds__CameraInfo_& m, const Sensor& s, const std::string& topic) {
  const Intrinsics& k = s.intrinsics();
  const double expected[9] = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  bool same = static_cast<int>(m.width_) == s.width() && static_cast<int>(m.height_) == s.height();
  for (int i = 0; i < 9; ++i) same = same && std::fabs(m.k_[i] - expected[i]) <= 1e-6;
  if (same) return;
  std::string got = "[";
  for (int i = 0; i < 9; ++i) got += (i ? ", " : "") + number_text(m.k_[i]);
  throw ConfigError("sensor " + s.name() + ": camera_info on " + topic + " (" + std::to_string(m.width_) + "x" +
                    std::to_string(m.height_) + ", K " + got + "]) differs from the cell's calibration (" +
                    std::to_string(s.width()) + "x" + std::to_string(s.height()) + ", fx " + number_text(k.fx) +
                    ", fy " + number_text(k.fy) + ", cx " + number_text(k.cx) + ", cy " + number_text(k.cy) + ")");
}

LiveInput::LiveInput(RosNode& node, std::span<const Sensor> sensors, const LiveTopics& topics, const RobotModel* robot)
    : sensors_(sensors), topics_(topics), robot_(robot), frames_(sensors.size()) {
  for (size_t i = 0; i < sensors.size(); ++i) {
    image_readers_.push_back(node.reader(&sensor_msgs_msg_dds__Image__desc, topics_.sensors[i].image));
    info_readers_.push_back(node.reader(&sensor_msgs_msg_dds__CameraInfo__desc, topics_.sensors[i].camera_info));
  }
  if (robot_) joint_reader_ = node.reader(&sensor_msgs_msg_dds__JointState__desc, topics_.joint_states);
}

bool LiveInput::poll() {
  bool received = false;
  void* sample = nullptr;
  dds_sample_info_t info;
  // Takes one sample at a time from `reader` into `use` (valid data only), returning its loan.
  auto drain = [&](dds_entity_t reader, auto&& use) {
    sample = nullptr;
    while (dds_take(reader, &sample, &info, 1, 1) > 0) {
      if (info.valid_data) use(sample);
      dds_return_loan(reader, &sample, 1);
      sample = nullptr;
    }
  };
  for (size_t i = 0; i < sensors_.size(); ++i) {
    drain(info_readers_[i], [&](void* s) {
      check_camera_info(*static_cast<sensor_msgs_msg_dds__CameraInfo_*>(s), sensors_[i], topics_.sensors[i].camera_info);
    });
    drain(image_readers_[i], [&](void* s) {
      decode_image(*static_cast<sensor_msgs_msg_dds__Image_*>(s), sensors_[i], topics_.sensors[i].image, frames_[i]);
      received = true;
    });
  }
  if (robot_)
    drain(joint_reader_, [&](void* s) {
      const auto& m = *static_cast<sensor_msgs_msg_dds__JointState_*>(s);
      if (!joints_) {
        // The first message names the joints; they are matched to the model by name.
        std::vector<std::string> names;
        for (uint32_t j = 0; j < m.name_._length; ++j) names.emplace_back(m.name_._buffer[j] ? m.name_._buffer[j] : "");
        joints_.emplace(topics_.joint_states, names);
        columns_ = joints_->columns_for(robot_joint_names(*robot_));
      }
      values_.assign(m.position_._buffer, m.position_._buffer + m.position_._length);
      joints_->add(seconds(m.header_.stamp_), values_);
    });
  return received;
}

double LiveInput::newest() const {
  double t = -INFINITY;
  for (const LiveFrame& f : frames_) t = std::max(t, f.stamp);
  return t;
}

double LiveInput::oldest() const {
  double t = INFINITY;
  for (const LiveFrame& f : frames_) t = std::min(t, f.stamp);
  return t;
}

double LiveInput::joint_time() const {
  return joints_ && joints_->sample_count() > 0 ? joints_->time(joints_->sample_count() - 1) : -INFINITY;
}

bool LiveInput::joint_state_at(double t, double max_age, std::span<double> q, std::string& problem) const {
  if (!joints_) {
    problem = "joint state: nothing received on " + topics_.joint_states;
    return false;
  }
  return tools::joint_state_at(*joints_, columns_, t, max_age, q, problem);
}

}  // namespace cellwatch::tools
