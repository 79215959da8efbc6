// cellwatch publish DIR: streams a recording (frame set and joint states) over DDS in real time,
// as the cell's cameras and controller would: per sensor sensor_msgs/Image (32FC1, metres) and
// sensor_msgs/CameraInfo, and sensor_msgs/JointState, stamped with the recording's times. What
// `cellwatch serve` (or any ROS 2 node) subscribes to.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "sensors/config_error.h"
#include "sensors/frame_set.h"
#include "sensors/image_io.h"
#include "sensors/joint_log.h"
#include "tools/recording.h"
#include "tools/ros_dds.h"

namespace cellwatch::tools {

namespace {

struct PublishArgs {
  std::string dir;
  int domain = 0;
  double wait_s = 10;
  double speed = 1;
};

void publish(const PublishArgs& a) {
  const FrameSet set = FrameSet::open(a.dir);
  std::optional<JointLog> joints;
  if (std::filesystem::exists(joint_log_path(a.dir))) joints.emplace(JointLog::load(joint_log_path(a.dir)));
  RosNode node(a.domain);
  const size_t n = set.sensors().size();
  std::vector<dds_entity_t> images, infos;
  for (const Sensor& s : set.sensors()) {
    images.push_back(node.writer(&sensor_msgs_msg_dds__Image__desc, depth_topic(s.name())));
    infos.push_back(node.writer(&sensor_msgs_msg_dds__CameraInfo__desc, camera_info_topic(s.name())));
  }
  const dds_entity_t joint_writer = joints ? node.writer(&sensor_msgs_msg_dds__JointState__desc, kJointStatesTopic) : 0;
  // Samples written before a subscriber is matched are lost (volatile topics): wait for one.
  for (const dds_entity_t w : images)
    if (!RosNode::wait_for_reader(w, a.wait_s))
      throw ConfigError("publish: no subscriber within " + std::to_string(a.wait_s) + " s");
  if (joints && !RosNode::wait_for_reader(joint_writer, a.wait_s))
    throw ConfigError("publish: no joint-state subscriber within " + std::to_string(a.wait_s) + " s");
  // The writer knows the reader before the reader knows the writer; what arrives in between from an
  // unknown writer is dropped. Discovery on one machine settles well within this.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::printf("cellwatch publish %s: %d frames of %zu sensors%s on domain %d\n", a.dir.c_str(), set.frame_count(), n,
              joints ? " and joint states" : "", a.domain);
  std::fflush(stdout);

  std::vector<char*> names;
  if (joints)
    for (const std::string& name : joints->joint_names()) names.push_back(const_cast<char*>(name.c_str()));
  std::vector<int> all_columns;
  if (joints)
    for (int c = 0; c < static_cast<int>(joints->joint_names().size()); ++c) all_columns.push_back(c);
  std::vector<double> q(all_columns.size());
  int next_joint = 0;
  DepthImage depth;
  char encoding[] = "32FC1", frame_id[] = "", model[] = "plumb_bob";
  double zeros[5] = {0, 0, 0, 0, 0};
  const auto wall0 = std::chrono::steady_clock::now();
  const double t0 = set.frame_count() > 0 ? set.time(0) : 0;
  for (int k = 0; k < set.frame_count(); ++k) {
    const double t = set.time(k);
    std::this_thread::sleep_until(wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                              std::chrono::duration<double>((t - t0) / a.speed)));
    // Joint states first, so that a frame's configuration is there when the frame is.
    for (; joints && next_joint < joints->sample_count() && joints->time(next_joint) <= t; ++next_joint) {
      joints->sample(joints->time(next_joint), all_columns, q);
      sensor_msgs_msg_dds__JointState_ m{};
      m.header_ = {ros_time(joints->time(next_joint)), frame_id};
      m.name_ = {static_cast<uint32_t>(names.size()), static_cast<uint32_t>(names.size()), names.data(), false};
      m.position_ = {static_cast<uint32_t>(q.size()), static_cast<uint32_t>(q.size()), q.data(), false};
      dds_write(joint_writer, &m);
    }
    for (size_t i = 0; i < n; ++i) {
      if (!set.holds(k, static_cast<int>(i))) continue;
      const Sensor& s = set.sensors()[i];
      // The image as the file holds it (a wrong size too: the subscriber is to notice); an
      // unreadable or missing one is not sent, so the subscriber sees the sensor fall silent.
      try {
        if (set.depth_format() == DepthFileFormat::npy)
          read_depth_npy(set.depth_path(k, static_cast<int>(i)), depth);
        else
          read_depth_png(set.depth_path(k, static_cast<int>(i)), depth);
      } catch (const ConfigError& e) {
        std::fprintf(stderr, "publish: %s: not sent\n", e.what());
        continue;
      }
      const builtin_interfaces_msg_dds__Time_ stamp = ros_time(t);
      sensor_msgs_msg_dds__CameraInfo_ info{};
      info.header_ = {stamp, frame_id};
      info.height_ = static_cast<uint32_t>(s.height());
      info.width_ = static_cast<uint32_t>(s.width());
      info.distortion_model_ = model;
      info.d_ = {5, 5, zeros, false};
      const Intrinsics& K = s.intrinsics();
      const double k9[9] = {K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1};
      const double r9[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      const double p12[12] = {K.fx, 0, K.cx, 0, 0, K.fy, K.cy, 0, 0, 0, 1, 0};
      std::memcpy(info.k_, k9, sizeof k9);
      std::memcpy(info.r_, r9, sizeof r9);
      std::memcpy(info.p_, p12, sizeof p12);
      dds_write(infos[i], &info);
      sensor_msgs_msg_dds__Image_ image{};
      image.header_ = {stamp, frame_id};
      image.height_ = static_cast<uint32_t>(depth.height);
      image.width_ = static_cast<uint32_t>(depth.width);
      image.encoding_ = encoding;
      image.step_ = static_cast<uint32_t>(depth.width * 4);
      const auto bytes = static_cast<uint32_t>(depth.size() * 4);
      image.data_ = {bytes, bytes, reinterpret_cast<uint8_t*>(depth.pixels.data()), false};
      dds_write(images[i], &image);
    }
  }
  // Let the reliable writers deliver what is in flight before the participant goes.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::printf("published %d frames\n", set.frame_count());
}

}  // namespace

void add_publish_command(CLI::App& app) {
  auto args = std::make_shared<PublishArgs>();
  auto* cmd = app.add_subcommand(
      "publish",
      "Stream a recording (frame set and joint states) over DDS in real time: per sensor sensor_msgs/Image (32FC1) on "
      "/NAME/depth/image_rect_raw and sensor_msgs/CameraInfo on /NAME/depth/camera_info, sensor_msgs/JointState on "
      "/joint_states, ROS 2 wire-compatible, stamped with the recording's times.");
  cmd->add_option("dir", args->dir, "Recording: the frame set's directory")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--domain", args->domain, "DDS domain (ROS_DOMAIN_ID), default 0")->check(CLI::Range(0, 232));
  cmd->add_option("--wait", args->wait_s, "Seconds to wait for subscribers before streaming (default 10)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--speed", args->speed, "Playback speed: 1 is real time (default), 0.5 half as fast")
      ->check(CLI::PositiveNumber);
  cmd->callback([args] { publish(*args); });
}

}  // namespace cellwatch::tools
