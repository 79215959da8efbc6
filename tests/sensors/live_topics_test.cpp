// The cell file's `live` section: defaults, overrides, and errors naming the file, key and value.
#include <gtest/gtest.h>

#include "sensors/cell_scenario.h"
#include "tests/sensors/sensors_test_support.h"

namespace cellwatch {
namespace {

using testing::error_of;

const char* kCell = R"(
cell: {clip_box: {min: [0, 0, 0], max: [4, 4, 2.5]}}
sensors:
  - {name: cam0, resolution: [64, 48], fov_deg: 60, depth: radial, range: [0.2, 6], pose: {position: [0, 0, 2], look_at: [2, 2, 0]}}
  - {name: cam1, resolution: [64, 48], fov_deg: 60, depth: radial, range: [0.2, 6], pose: {position: [4, 4, 2], look_at: [2, 2, 0]}}
)";

CellScenario cell_with(const std::string& live) { return parse_cell_scenario(ConfigNode::parse(kCell + live, "cell.yaml")); }

TEST(LiveTopics, DefaultsAreTheRosDepthCameraNames) {
  const CellScenario sc = cell_with("");
  ASSERT_EQ(sc.live.sensors.size(), 2u);
  EXPECT_EQ(sc.live.sensors[1].image, "/cam1/depth/image_rect_raw");
  EXPECT_EQ(sc.live.sensors[1].camera_info, "/cam1/depth/camera_info");
  EXPECT_EQ(sc.live.joint_states, "/joint_states");
  EXPECT_EQ(sc.live.reports, "/cellwatch");
  EXPECT_EQ(sc.live.rate_hz, 0);
}

TEST(LiveTopics, TheCellFileNamesEveryTopicAndTheRate) {
  const CellScenario sc = cell_with(R"(live:
  rate_hz: 20
  joint_states: /ur/joint_states
  reports: /cell3/safety
  sensors:
    cam1: {image: /wall/camera/depth/image_raw}
)");
  EXPECT_EQ(sc.live.rate_hz, 20);
  EXPECT_EQ(sc.live.joint_states, "/ur/joint_states");
  EXPECT_EQ(sc.live.reports, "/cell3/safety");
  EXPECT_EQ(sc.live.sensors[0].image, "/cam0/depth/image_rect_raw");
  EXPECT_EQ(sc.live.sensors[1].image, "/wall/camera/depth/image_raw");
  EXPECT_EQ(sc.live.sensors[1].camera_info, "/cam1/depth/camera_info");
}

TEST(LiveTopics, MistakesAreErrorsNamingTheKeyAndValue) {
  const std::string unknown = error_of([] { cell_with("live: {rate: 20}\n"); });
  EXPECT_NE(unknown.find("cell.yaml: live.rate: unknown key 'rate' (allowed here: rate_hz, joint_states, reports, sensors)"),
            std::string::npos)
      << unknown;
  const std::string no_sensor = error_of([] { cell_with("live: {sensors: {cam2: {image: /a}}}\n"); });
  EXPECT_NE(no_sensor.find("live.sensors.cam2: the cell has no sensor 'cam2' (its sensors: cam0, cam1)"),
            std::string::npos)
      << no_sensor;
  for (const char* bad : {"cam0/depth", "/cam0/", "/cam0//depth", "/0cam/depth", "/cam 0", "/"}) {
    const std::string e = error_of([&] { cell_with(std::string("live: {joint_states: '") + bad + "'}\n"); });
    EXPECT_NE(e.find("live.joint_states: expected an absolute ROS topic name"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find(std::string("got '") + bad + "'"), std::string::npos) << e;
  }
  const std::string twice = error_of([] { cell_with("live: {sensors: {cam1: {image: /cam0/depth/image_rect_raw}}}\n"); });
  EXPECT_NE(twice.find("live.sensors.cam1: image topic /cam0/depth/image_rect_raw is also sensor cam0's"),
            std::string::npos)
      << twice;
  const std::string rate = error_of([] { cell_with("live: {rate_hz: 0}\n"); });
  EXPECT_NE(rate.find("live.rate_hz"), std::string::npos) << rate;
}

}  // namespace
}  // namespace cellwatch
