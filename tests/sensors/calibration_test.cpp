#include "sensors/calibration.h"

#include <gtest/gtest.h>

#include <fstream>

#include "sensors/pose_config.h"
#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::error_of;

TEST(Calibration, RoundTripIsExact) {
  auto rng = testing::test_rng();
  const std::string dir = testing::temp_dir();
  for (int i = 0; i < testing::property_cases(50); ++i) {
    const Sensor s = testing::random_sensor(rng, i % 2 ? DepthKind::radial : DepthKind::planar, 160, 120,
                                            testing::uniform_vec3(rng, -3, 3));
    write_calibration(dir + "/cam.yaml", s);
    const Sensor r = load_calibration(dir + "/cam.yaml");
    EXPECT_EQ(r.name(), s.name());
    EXPECT_EQ(r.width(), s.width());
    EXPECT_EQ(r.height(), s.height());
    EXPECT_EQ(r.intrinsics(), s.intrinsics());
    EXPECT_EQ(r.depth_kind(), s.depth_kind());
    EXPECT_EQ(r.min_range(), s.min_range());
    EXPECT_EQ(r.max_range(), s.max_range());
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_EQ(r.X_WS().R.m[a][b], s.X_WS().R.m[a][b]);
    EXPECT_EQ(r.X_WS().t, s.X_WS().t);
  }
}

// A file as ROS's camera_calibration writes it (plus the cellwatch keys) loads directly.
TEST(Calibration, ReadsRosCameraInfoFieldNames) {
  const char* text = R"(
image_width: 640
image_height: 480
camera_name: realsense
camera_matrix:
  rows: 3
  cols: 3
  data: [615.2, 0, 320.5, 0, 615.9, 240.1, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [615.2, 0, 320.5, 0, 0, 615.9, 240.1, 0, 0, 0, 1, 0]
depth: planar
range: [0.3, 6]
pose: {position: [1, 2, 2.5], look_at: [0, 0, 0]}
)";
  const Sensor::Config c = read_calibration(ConfigNode::parse(text, "rs.yaml"));
  EXPECT_EQ(c.name, "realsense");
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.intrinsics, (Intrinsics{615.2, 615.9, 320.5, 240.1}));
  EXPECT_EQ(c.depth_kind, DepthKind::planar);
  EXPECT_EQ(c.min_range, 0.3);
  // Message-style K/D lists too.
  const Sensor::Config k = read_calibration(
      ConfigNode::parse("camera_name: c\nimage_width: 4\nimage_height: 3\nK: [2, 0, 1.5, 0, 2, 1, 0, 0, 1]\nD: []\n"
                        "depth: radial\nrange: [0.1, 2]\npose: {matrix: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}\n",
                        "k.yaml"));
  EXPECT_EQ(k.intrinsics, (Intrinsics{2, 2, 1.5, 1}));
}

std::string calibration_error(const std::string& replace, const std::string& by) {
  std::string text =
      "camera_name: cam0\nimage_width: 160\nimage_height: 120\n"
      "camera_matrix: {rows: 3, cols: 3, data: [200, 0, 79.5, 0, 200, 59.5, 0, 0, 1]}\n"
      "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n"
      "depth: radial\nrange: [0.2, 7.5]\npose: {position: [0, 0, 3], rpy: [3.14159265358979, 0, 0]}\n";
  const size_t at = text.find(replace);
  EXPECT_NE(at, std::string::npos) << replace;
  text.replace(at, replace.size(), by);
  return error_of([&] {
    const ConfigNode root = ConfigNode::parse(text, "cam0.yaml");
    make_sensor(read_calibration(root), root);
  });
}

TEST(Calibration, ErrorsNameFileKeyAndValue) {
  EXPECT_EQ(calibration_error("image_width", "image_width"), "");
  EXPECT_EQ(calibration_error("data: [0, 0, 0, 0, 0]", "data: [0.1, 0, 0, 0, 0]"),
            "cam0.yaml: distortion_coefficients: lens distortion is not modelled by cellwatch (rectify the images "
            "first); coefficients must be 0, got {rows: 1, cols: 5, data: [0.1, 0, 0, 0, 0]}");
  EXPECT_EQ(calibration_error("200, 0, 79.5", "200, 1, 79.5"),
            "cam0.yaml: camera_matrix: expected [fx, 0, cx, 0, fy, cy, 0, 0, 1] (no skew), got {rows: 3, cols: 3, "
            "data: [200, 1, 79.5, 0, 200, 59.5, 0, 0, 1]}");
  EXPECT_EQ(calibration_error("[200, 0, 79.5", "[-200, 0, 79.5"),
            "cam0.yaml: (top level): sensor 'cam0': focal length fx must be positive, got -200");
  EXPECT_EQ(calibration_error("depth: radial", "depth: spherical"),
            "cam0.yaml: depth: expected radial or planar, got spherical");
  EXPECT_EQ(calibration_error("range: [0.2, 7.5]", "range: [3, 2]"),
            "cam0.yaml: range: expected [min, max] with 0 < min < max, got [3, 2]");
  EXPECT_EQ(calibration_error("image_width: 160", "image_width: wide"),
            "cam0.yaml: image_width: expected an integer, got wide");
  EXPECT_EQ(calibration_error("image_width: 160", "image_width: 0"),
            "cam0.yaml: (top level): sensor 'cam0': resolution must be 1..16384 pixels per side, got 0 x 120");
  EXPECT_EQ(
      calibration_error("depth: radial", "depth: radial\nfov: 3"),
      "cam0.yaml: fov: unknown key 'fov' (allowed here: camera_name, image_width, image_height, camera_matrix, "
      "K, k, distortion_model, distortion_coefficients, D, d, rectification_matrix, R, r, projection_matrix, P, p, "
      "depth, range, pose)");
}

TEST(PoseConfig, AllFormsAndTheirErrors) {
  auto pose = [](const std::string& text) { return read_pose(ConfigNode::parse(text, "p.yaml")); };
  auto err = [&](const std::string& text) { return error_of([&] { pose(text); }); };
  const Pose a = pose("{position: [1, 2, 3], rpy: [0.1, 0.2, 0.3]}");
  EXPECT_EQ(a.t, (Vec3{1, 2, 3}));
  EXPECT_NEAR(norm(a.R.to_rpy() - Vec3{0.1, 0.2, 0.3}), 0, 1e-12);
  const Pose b = pose("{position: [0, 0, 3], look_at: [1, 0, 3]}");
  EXPECT_NEAR(norm(b.R.column(2) - Vec3{1, 0, 0}), 0, 1e-12);
  const Pose c = pose("{matrix: [[0, -1, 0, 1], [1, 0, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]}");
  EXPECT_EQ(c.t, (Vec3{1, 2, 3}));
  EXPECT_EQ(c.R.column(0), (Vec3{0, 1, 0}));
  EXPECT_EQ(pose("{position: [4, 5, 6]}").R.column(0), (Vec3{1, 0, 0}));
  EXPECT_EQ(err("{position: [0, 0, 3], look_at: [0, 0, 0]}"),
            "p.yaml: look_at: look_at: the view direction is (anti)parallel to up, image up is undefined (look_at [0, "
            "0, 0], position [0, 0, 3])");
  EXPECT_EQ(err("{position: [0, 0, 3], look_at: [1, 0, 0], rpy: [0, 0, 0]}"),
            "p.yaml: rpy: give either look_at or rpy, not both");
  EXPECT_EQ(err("{position: [0, 0, 3], up: [1, 0, 0]}"), "p.yaml: up: up is only meaningful with look_at");
  EXPECT_EQ(err("{matrix: [[2, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]}"),
            "p.yaml: matrix: rotation is not orthonormal (|R^T R - I|, |det R - 1| up to 3), got [[2, 0, 0, 1], [0, 1, "
            "0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]");
  EXPECT_EQ(
      err("{matrix: [[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 1, 1]]}"),
      "p.yaml: matrix: last row must be [0, 0, 0, 1], got [[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 1, 1]]");
  EXPECT_EQ(err("{matrix: [1, 2, 3]}"),
            "p.yaml: matrix: expected a 4x4 matrix (4 rows of 4 numbers, or 16 numbers row-major), got [1, 2, 3]");
  EXPECT_EQ(err("{position: [0, 0], rpy: [0, 0, 0]}"), "p.yaml: position: expected 3 numbers, got [0, 0]");
  EXPECT_EQ(err("{position: [0, 0, 1], yaw: 1}"),
            "p.yaml: yaw: unknown key 'yaw' (allowed here: position, look_at, up, rpy, matrix)");
  EXPECT_EQ(err("{matrix: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], position: [0, 0, 0]}"),
            "p.yaml: position: give either matrix or position with look_at/rpy, not both");
}

}  // namespace
}  // namespace cellwatch
