// What `cellwatch serve` makes of each message, without DDS: images in both encodings (padded rows,
// millimetres to metres), and every malformed image an unsafe frame naming the sensor, the topic
// and what is wrong; a camera_info other than the cell's calibration an error naming the sensor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "sensors/config_error.h"
#include "tools/live_input.h"

namespace cellwatch::tools {
namespace {

Sensor sensor(int width, int height) {
  Sensor::Config c;
  c.name = "cam0";
  c.width = width;
  c.height = height;
  c.intrinsics = Intrinsics::from_fov(width, height, 60, 45);
  c.min_range = 0.2;
  c.max_range = 6;
  return Sensor(c);
}

// An image message over `bytes` (kept by the caller), `step` bytes per row.
sensor_msgs_msg_dds__Image_ image(const char* encoding, int width, int height, uint32_t step, std::vector<uint8_t>& bytes) {
  sensor_msgs_msg_dds__Image_ m{};
  m.header_.stamp_ = ros_time(12.25);
  m.encoding_ = const_cast<char*>(encoding);
  m.width_ = static_cast<uint32_t>(width);
  m.height_ = static_cast<uint32_t>(height);
  m.step_ = step;
  m.data_._buffer = bytes.data();
  m.data_._length = static_cast<uint32_t>(bytes.size());
  return m;
}

const std::string kTopic = "/cam0/depth/image_rect_raw";

TEST(LiveInput, BothEncodingsDecodeExactlyWithPaddedRows) {
  const Sensor s = sensor(5, 3);
  // 32FC1 with 4 bytes of padding per row.
  std::vector<uint8_t> f32(3 * 24, 0xAB);
  for (int v = 0; v < 3; ++v)
    for (int u = 0; u < 5; ++u) {
      const float d = u == 2 && v == 1 ? NAN : 0.5f + 0.25f * static_cast<float>(u + 5 * v);
      std::memcpy(&f32[static_cast<size_t>(v * 24 + 4 * u)], &d, 4);
    }
  LiveFrame f;
  decode_image(image("32FC1", 5, 3, 24, f32), s, kTopic, f);
  ASSERT_EQ(f.status, FrameStatus::ok) << f.problem;
  EXPECT_EQ(f.stamp, 12.25);
  EXPECT_EQ(f.depth.at(4, 2), 0.5f + 0.25f * 14);
  EXPECT_TRUE(std::isnan(f.depth.at(2, 1)));
  // 16UC1 millimetres, 0 invalid, 2 bytes of padding per row.
  std::vector<uint8_t> u16(3 * 12, 0xCD);
  for (int v = 0; v < 3; ++v)
    for (int u = 0; u < 5; ++u) {
      const uint16_t mm = u == 0 && v == 0 ? 0 : static_cast<uint16_t>(1000 + 7 * (u + 5 * v));
      std::memcpy(&u16[static_cast<size_t>(v * 12 + 2 * u)], &mm, 2);
    }
  decode_image(image("16UC1", 5, 3, 12, u16), s, kTopic, f);
  ASSERT_EQ(f.status, FrameStatus::ok) << f.problem;
  EXPECT_FLOAT_EQ(f.depth.at(3, 2), 1.0f + 0.007f * 13);
  EXPECT_FALSE(f.depth.at(0, 0) > 0) << "0 mm is no reading";
}

TEST(LiveInput, MalformedImagesAreUnsafeFramesNamingTopicAndProblem) {
  const Sensor s = sensor(5, 3);
  std::vector<uint8_t> bytes(3 * 20, 0);
  struct Case {
    sensor_msgs_msg_dds__Image_ m;
    FrameStatus status;
    std::string why;
  };
  auto big_endian = image("32FC1", 5, 3, 20, bytes);
  big_endian.is_bigendian_ = 1;
  std::vector<uint8_t> short_bytes(3 * 20 - 1, 0);
  const std::vector<Case> cases = {
      {image("rgb8", 5, 3, 15, bytes), FrameStatus::unreadable, "encoding 'rgb8' (expected 32FC1 or 16UC1)"},
      {image("", 5, 3, 20, bytes), FrameStatus::unreadable, "encoding '' (expected 32FC1 or 16UC1)"},
      {image("32FC1", 4, 3, 16, bytes), FrameStatus::wrong_size, "image is 4x3, sensor 'cam0' is 5x3"},
      {image("32FC1", 5, 3, 16, bytes), FrameStatus::unreadable, "step 16 and 60 bytes do not hold the image"},
      {image("32FC1", 5, 3, 20, short_bytes), FrameStatus::unreadable, "step 20 and 59 bytes do not hold the image"},
      {big_endian, FrameStatus::unreadable, "big-endian data"},
  };
  for (const Case& c : cases) {
    LiveFrame f;
    decode_image(c.m, s, kTopic, f);
    EXPECT_EQ(f.status, c.status) << c.why;
    EXPECT_EQ(f.problem, "sensor cam0: frame on " + kTopic + ": " + c.why);
    EXPECT_EQ(f.stamp, 12.25) << "a bad frame still counts as the sensor's latest";
  }
}

TEST(LiveInput, ACameraInfoOtherThanTheCalibrationIsAnError) {
  const Sensor s = sensor(64, 48);
  const Intrinsics& k = s.intrinsics();
  sensor_msgs_msg_dds__CameraInfo_ m{};
  m.width_ = 64;
  m.height_ = 48;
  const double K[9] = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  std::memcpy(m.k_, K, sizeof K);
  EXPECT_NO_THROW(check_camera_info(m, s, "/cam0/depth/camera_info"));
  m.k_[2] += 1e-3;
  try {
    check_camera_info(m, s, "/cam0/depth/camera_info");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor cam0: camera_info on /cam0/depth/camera_info (64x48, K ["),
              std::string::npos)
        << e.what();
  }
  m.k_[2] = k.cx;
  m.height_ = 47;
  EXPECT_THROW(check_camera_info(m, s, "/cam0/depth/camera_info"), ConfigError);
}

}  // namespace
}  // namespace cellwatch::tools
