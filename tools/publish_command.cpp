// cellwatch publish: the cell's cameras and controller as DDS publishers (ROS 2 wire-compatible,
// tools/ros_dds.h), what `cellwatch serve` (or any ROS 2 node) subscribes to:
//   publish DIR                      streams a recording (frame set and joint states);
//   publish SCENARIO --sensor NAME   a sensor node: simulates one camera of the scenario;
//   publish SCENARIO --joints        the robot's joint states along the scenario's trajectory.
// Per sensor sensor_msgs/Image (32FC1, metres) and sensor_msgs/CameraInfo, and
// sensor_msgs/JointState, stamped with the recording's or the simulation's times, in real time.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "robot/robot_config.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_scenario.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"
#include "sensors/frame_set.h"
#include "sensors/image_io.h"
#include "sensors/joint_log.h"
#include "sensors/live_topics.h"
#include "tools/command_line.h"
#include "tools/recording.h"
#include "tools/ros_dds.h"
#include "tools/simulated_cell.h"

namespace cellwatch::tools {

namespace {

struct PublishArgs {
  std::string source;
  std::string sensor;
  bool joints = false;
  int frames = -1;
  int start = 0;
  bool no_noise = false;
  int domain = 0;
  double wait_s = 10;
  double speed = 1;
  double at = 0;  // system-clock seconds of the first frame; 0: when subscribers are there
  std::string encoding = "32FC1";
};

// The writers of one publishing process and the messages they send.
class Publisher {
 public:
  // `millimetres`: images as 16UC1 (RealSense's Z16) instead of 32FC1.
  // sensors[i] publishes on topics.sensors[i]'s topics; the joints on topics.joint_states.
  Publisher(int domain, const std::vector<const Sensor*>& sensors, const std::vector<SensorTopics>& sensor_topics,
            const std::vector<std::string>& joint_names, const std::string& joint_topic, bool millimetres)
      : node_(domain), sensors_(sensors), joint_names_(joint_names), millimetres_(millimetres) {
    if (millimetres) std::strcpy(encoding_, "16UC1");
    for (const SensorTopics& t : sensor_topics) {
      images_.push_back(node_.writer(&sensor_msgs_msg_dds__Image__desc, t.image));
      infos_.push_back(node_.writer(&sensor_msgs_msg_dds__CameraInfo__desc, t.camera_info));
    }
    if (!joint_names.empty()) joints_ = node_.writer(&sensor_msgs_msg_dds__JointState__desc, joint_topic);
    for (const std::string& name : joint_names_) names_.push_back(const_cast<char*>(name.c_str()));
  }

  // Samples written before a subscriber is matched are lost (volatile topics): wait for one on
  // every writer. The writer knows the reader before the reader knows the writer, and what arrives
  // in between from an unknown writer is dropped; discovery on one machine settles well within
  // the half second after.
  void wait_for_subscribers(double timeout_s) {
    std::vector<dds_entity_t> all = images_;
    if (joints_) all.push_back(joints_);
    for (const dds_entity_t w : all)
      if (!RosNode::wait_for_reader(w, timeout_s))
        throw ConfigError("publish: no subscriber within " + std::to_string(timeout_s) + " s");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }

  void write_joints(double t, std::span<const double> q) {
    sensor_msgs_msg_dds__JointState_ m{};
    m.header_ = {ros_time(t), frame_id_};
    m.name_ = {static_cast<uint32_t>(names_.size()), static_cast<uint32_t>(names_.size()), names_.data(), false};
    m.position_ = {static_cast<uint32_t>(q.size()), static_cast<uint32_t>(q.size()), const_cast<double*>(q.data()), false};
    dds_write(joints_, &m);
  }

  // Sensor i's camera_info and depth image (as it is, a wrong size too: the subscriber is to notice).
  void write_frame(size_t i, double t, DepthImage& depth) {
    const Sensor& s = *sensors_[i];
    const builtin_interfaces_msg_dds__Time_ stamp = ros_time(t);
    sensor_msgs_msg_dds__CameraInfo_ info{};
    info.header_ = {stamp, frame_id_};
    info.height_ = static_cast<uint32_t>(s.height());
    info.width_ = static_cast<uint32_t>(s.width());
    info.distortion_model_ = model_;
    info.d_ = {5, 5, zeros_, false};
    const Intrinsics& K = s.intrinsics();
    const double k9[9] = {K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1};
    const double r9[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double p12[12] = {K.fx, 0, K.cx, 0, 0, K.fy, K.cy, 0, 0, 0, 1, 0};
    std::memcpy(info.k_, k9, sizeof k9);
    std::memcpy(info.r_, r9, sizeof r9);
    std::memcpy(info.p_, p12, sizeof p12);
    dds_write(infos_[i], &info);
    sensor_msgs_msg_dds__Image_ image{};
    image.header_ = {stamp, frame_id_};
    image.height_ = static_cast<uint32_t>(depth.height);
    image.width_ = static_cast<uint32_t>(depth.width);
    image.encoding_ = encoding_;
    uint8_t* data = reinterpret_cast<uint8_t*>(depth.pixels.data());
    int bytes_per_pixel = 4;
    if (millimetres_) {
      mm_.resize(depth.size());
      for (size_t p = 0; p < depth.size(); ++p) mm_[p] = depth_millimetres(depth.pixels[p]);
      data = reinterpret_cast<uint8_t*>(mm_.data());
      bytes_per_pixel = 2;
    }
    image.step_ = static_cast<uint32_t>(depth.width * bytes_per_pixel);
    const auto bytes = static_cast<uint32_t>(depth.size()) * static_cast<uint32_t>(bytes_per_pixel);
    image.data_ = {bytes, bytes, data, false};
    dds_write(images_[i], &image);
  }

  // Lets the reliable writers deliver what is in flight before the participant goes.
  static void drain() { std::this_thread::sleep_for(std::chrono::milliseconds(500)); }

 private:
  RosNode node_;
  std::vector<const Sensor*> sensors_;
  std::vector<std::string> joint_names_;
  std::vector<char*> names_;
  std::vector<dds_entity_t> images_, infos_;
  dds_entity_t joints_ = 0;
  bool millimetres_;
  std::vector<uint16_t> mm_;
  char encoding_[6] = "32FC1", frame_id_[1] = "", model_[10] = "plumb_bob";
  double zeros_[5] = {0, 0, 0, 0, 0};
};

// Real time (times `speed`): waits until the wall-clock moment of time t, the first time t0 at
// `at` (system-clock seconds; 0: now), so that several processes given one `at` keep step.
class Pacer {
 public:
  Pacer(double t0, double speed, double at) : t0_(t0), speed_(speed) {
    using namespace std::chrono;
    start_ = at > 0 ? system_clock::time_point(duration_cast<system_clock::duration>(duration<double>(at)))
                    : system_clock::now();
  }
  void wait_for(double t) const {
    std::this_thread::sleep_until(start_ + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                               std::chrono::duration<double>((t - t0_) / speed_)));
  }

 private:
  double t0_, speed_;
  std::chrono::system_clock::time_point start_;
};

void publish_recording(const PublishArgs& a) {
  const FrameSet set = FrameSet::open(a.source);
  std::optional<JointLog> joints;
  if (std::filesystem::exists(joint_log_path(a.source))) joints.emplace(JointLog::load(joint_log_path(a.source)));
  std::vector<const Sensor*> sensors;
  for (const Sensor& s : set.sensors()) sensors.push_back(&s);
  // A recording carries no cell file: the default topics of its sensors' names.
  const LiveTopics topics = LiveTopics::defaults(set.sensors());
  Publisher out(a.domain, sensors, topics.sensors, joints ? joints->joint_names() : std::vector<std::string>{},
                topics.joint_states, a.encoding == "16UC1");
  out.wait_for_subscribers(a.wait_s);
  std::printf("cellwatch publish %s: %d frames of %zu sensors%s on domain %d\n", a.source.c_str(), set.frame_count(),
              sensors.size(), joints ? " and joint states" : "", a.domain);
  std::fflush(stdout);
  std::vector<int> all_columns;
  if (joints)
    for (int c = 0; c < static_cast<int>(joints->joint_names().size()); ++c) all_columns.push_back(c);
  std::vector<double> q(all_columns.size());
  int next_joint = 0;
  DepthImage depth;
  const Pacer pace(set.frame_count() > 0 ? set.time(0) : 0, a.speed, a.at);
  for (int k = 0; k < set.frame_count(); ++k) {
    const double t = set.time(k);
    pace.wait_for(t);
    // Joint states first, so that a frame's configuration is there when the frame is.
    for (; joints && next_joint < joints->sample_count() && joints->time(next_joint) <= t; ++next_joint) {
      joints->sample(joints->time(next_joint), all_columns, q);
      out.write_joints(joints->time(next_joint), q);
    }
    for (size_t i = 0; i < sensors.size(); ++i) {
      if (!set.holds(k, static_cast<int>(i))) continue;
      // The file as it is; an unreadable or missing one is not sent (the sensor falls silent).
      try {
        if (set.depth_format() == DepthFileFormat::npy)
          read_depth_npy(set.depth_path(k, static_cast<int>(i)), depth);
        else
          read_depth_png(set.depth_path(k, static_cast<int>(i)), depth);
      } catch (const ConfigError& e) {
        std::fprintf(stderr, "publish: %s: not sent\n", e.what());
        continue;
      }
      out.write_frame(i, t, depth);
    }
  }
  Publisher::drain();
  std::printf("published %d frames\n", set.frame_count());
}

// A node of the simulated cell: one camera (the paper's slave) or the robot's joint states.
void publish_simulation(const PublishArgs& a) {
  if (a.sensor.empty() == !a.joints)
    throw ConfigError("publish " + a.source + ": give either --sensor NAME or --joints (or a recording directory)");
  SimulatedCell cell(a.source);
  const CellScenario& scenario = cell.scenario;
  const std::optional<RobotConfig>& robot = cell.robot;
  if (a.joints && !robot) throw ConfigError("publish " + a.source + " --joints: the scenario has no robot");
  int sensor = -1;
  for (size_t i = 0; i < scenario.sensors.size(); ++i)
    if (scenario.sensors[i].name() == a.sensor) sensor = static_cast<int>(i);
  if (!a.sensor.empty() && sensor < 0) throw ConfigError("publish " + a.source + ": no sensor named '" + a.sensor + "'");
  std::vector<const Sensor*> sensors;
  std::vector<SensorTopics> topics;  // the cell file's live section names them
  if (sensor >= 0) {
    sensors.push_back(&scenario.sensors[static_cast<size_t>(sensor)]);
    topics.push_back(scenario.live.sensors[static_cast<size_t>(sensor)]);
  }
  Publisher out(a.domain, sensors, topics, a.joints ? robot_joint_names(*robot->model) : std::vector<std::string>{},
                scenario.live.joint_states, a.encoding == "16UC1");
  out.wait_for_subscribers(a.wait_s);
  const int frames = a.frames >= 0 ? a.frames : scenario.run.frames;
  std::printf("cellwatch publish %s: %s, frames %d..%d at %.4g Hz on domain %d\n", a.source.c_str(),
              a.joints ? "joint states" : ("sensor " + a.sensor).c_str(), a.start, a.start + frames - 1,
              scenario.run.rate_hz, a.domain);
  std::fflush(stdout);
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  std::vector<double> q(robot ? static_cast<size_t>(robot->model->dof()) : 0);
  const Pacer pace(scenario.run.frame_time(a.start), a.speed, a.at);
  for (int k = a.start; k < a.start + frames; ++k) {
    const double t = scenario.run.frame_time(k);
    if (a.joints) {
      pace.wait_for(t);
      robot->trajectory.sample(t, q);  // the configuration the simulated robot has at t
      out.write_joints(t, q);
    } else {
      // The frame is rendered first and sent at its time, as a camera sends what it has exposed.
      cell.sim.render_frame(k, depth, ids, !a.no_noise);
      pace.wait_for(t);
      out.write_frame(0, t, depth[static_cast<size_t>(sensor)]);
    }
  }
  Publisher::drain();
  std::printf("published %d frames\n", frames);
}

void publish(const PublishArgs& a) {
  if (std::filesystem::is_directory(a.source))
    publish_recording(a);
  else
    publish_simulation(a);
}

}  // namespace

void add_publish_command(CommandLine& app) {
  auto args = std::make_shared<PublishArgs>();
  Command cmd = app.add_command(
      "publish",
      "Publish depth images and joint states over DDS in real time, ROS 2 wire-compatible: a recording (DIR), or one "
      "simulated camera (SCENARIO --sensor NAME) or the simulated robot's joint states (SCENARIO --joints). Images: "
      "sensor_msgs/Image 32FC1 on /NAME/depth/image_rect_raw with sensor_msgs/CameraInfo on /NAME/depth/camera_info; "
      "joints: sensor_msgs/JointState on /joint_states.");
  cmd.add_option("source", args->source, "Recording directory, or scenario YAML file").required().check(Check::existing_path());
  cmd.add_option("--sensor", args->sensor, "With a scenario: the camera this node simulates");
  cmd.add_flag("--joints", args->joints, "With a scenario: publish the robot's joint states");
  cmd.add_option("--frames", args->frames, "With a scenario: frames to publish (default: run.frames)")
      .check(Check::positive());
  cmd.add_option("--start", args->start, "With a scenario: first frame (default 0)").check(Check::non_negative());
  cmd.add_flag("--no-noise", args->no_noise, "With a scenario: noise-free camera");
  cmd.add_option("--domain", args->domain, "DDS domain (ROS_DOMAIN_ID), default 0").check(Check::range(0, 232));
  cmd.add_option("--wait", args->wait_s, "Seconds to wait for subscribers before publishing (default 10)")
      .check(Check::positive());
  cmd.add_option("--speed", args->speed, "Playback speed: 1 is real time (default), 0.5 half as fast")
      .check(Check::positive());
  cmd.add_option("--at", args->at,
                  "Publish the first frame at this system-clock time (seconds since 1970), so that several nodes keep "
                  "step (default: once subscribed)")
      .check(Check::positive());
  cmd.add_option("--encoding", args->encoding,
                  "Depth images as 32FC1 (float metres, default) or 16UC1 (millimetres, 0 = invalid, as RealSense)")
      .check(Check::member({"32FC1", "16UC1"}));
  cmd.callback([args] { publish(*args); });
}

}  // namespace cellwatch::tools
