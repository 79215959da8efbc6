#include "sensors/calibration.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "sensors/config_error.h"
#include "sensors/number_text.h"
#include "sensors/pose_config.h"

namespace cellwatch {

namespace {

// A ROS matrix {rows, cols, data} or a plain list, with exactly n entries.
std::vector<double> read_ros_matrix(const ConfigNode& m, size_t n) {
  if (m.is_map()) {
    m.check_keys({"rows", "cols", "data"});
    return m["data"].as_doubles(n);
  }
  return m.as_doubles(n);
}

// The first present key among alternatives (e.g. camera_matrix, K, k), or a missing node named
// after the first.
ConfigNode first_of(const ConfigNode& root, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (root.has(k)) return root[k];
  return root[*keys.begin()];
}

}  // namespace

DepthKind read_depth_kind(const ConfigNode& node) {
  const std::string s = node.as_string();
  if (s == "radial") return DepthKind::radial;
  if (s == "planar") return DepthKind::planar;
  node.fail("expected radial or planar, got " + node.text());
}

void read_range(const ConfigNode& node, double& min_range, double& max_range) {
  const auto r = node.as_doubles(2);
  if (!(r[0] > 0 && r[1] > r[0])) node.fail("expected [min, max] with 0 < min < max, got " + node.text());
  min_range = r[0];
  max_range = r[1];
}

Sensor make_sensor(const Sensor::Config& config, const ConfigNode& node) {
  try {
    return Sensor(config);
  } catch (const ConfigError& e) {
    node.fail(e.what());
  }
}

Sensor::Config read_calibration(const ConfigNode& root) {
  root.check_keys({"camera_name", "image_width", "image_height", "camera_matrix", "K", "k", "distortion_model",
                   "distortion_coefficients", "D", "d", "rectification_matrix", "R", "r", "projection_matrix", "P", "p",
                   "depth", "range", "pose"});
  Sensor::Config c;
  c.name = root["camera_name"].as_string();
  c.width = root["image_width"].as_int();
  c.height = root["image_height"].as_int();
  const ConfigNode km = first_of(root, {"camera_matrix", "K", "k"});
  const auto k = read_ros_matrix(km, 9);
  if (k[1] != 0 || k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1)
    km.fail("expected [fx, 0, cx, 0, fy, cy, 0, 0, 1] (no skew), got " + km.text());
  c.intrinsics = {k[0], k[4], k[2], k[5]};
  const ConfigNode dm = first_of(root, {"distortion_coefficients", "D", "d"});
  if (dm.exists()) {
    const ConfigNode data = dm.is_map() ? dm["data"] : dm;
    if (dm.is_map()) dm.check_keys({"rows", "cols", "data"});
    for (double x : data.as_doubles())
      if (x != 0)
        dm.fail(
            "lens distortion is not modelled by cellwatch (rectify the images first); coefficients must be 0, got " +
            dm.text());
  }
  const ConfigNode rm = first_of(root, {"rectification_matrix", "R", "r"});
  if (rm.exists()) {
    const auto r = read_ros_matrix(rm, 9);
    for (int i = 0; i < 9; ++i)
      if (std::fabs(r[static_cast<size_t>(i)] - (i % 4 == 0 ? 1.0 : 0.0)) > 1e-12)
        rm.fail("cellwatch models rectified monocular cameras: expected the identity, got " + rm.text());
  }
  c.depth_kind = read_depth_kind(root["depth"]);
  read_range(root["range"], c.min_range, c.max_range);
  c.X_WS = read_pose(root["pose"]);
  return c;
}

Sensor load_calibration(const std::string& path) {
  const ConfigNode root = ConfigNode::load_file(path);
  return make_sensor(read_calibration(root), root);
}

std::string calibration_yaml(const Sensor& s) {
  const Intrinsics& k = s.intrinsics();
  std::ostringstream o;
  o << "# cellwatch sensor calibration. Intrinsics use ROS camera_info field names; lens distortion is not\n"
       "# modelled (images are rectified), so the distortion coefficients are zero.\n";
  o << "camera_name: " << s.name() << "\n";
  o << "image_width: " << s.width() << "\nimage_height: " << s.height() << "\n";
  const auto x = [](double v) { return exact_number_text(v); };
  o << "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << x(k.fx) << ", 0, " << x(k.cx) << ", 0, " << x(k.fy) << ", "
    << x(k.cy) << ", 0, 0, 1]\n";
  o << "distortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0, 0, 0, 0, 0]\n";
  o << "depth: " << to_string(s.depth_kind()) << "\n";
  o << "range: [" << x(s.min_range()) << ", " << x(s.max_range()) << "]\n";
  o << "pose:  # X_WS: sensor frame (+z optical axis, +x right, +y down) in the world frame\n  matrix:\n";
  const Pose& X = s.X_WS();
  for (int r = 0; r < 3; ++r)
    o << "    - [" << x(X.R.m[r][0]) << ", " << x(X.R.m[r][1]) << ", " << x(X.R.m[r][2]) << ", " << x(X.t[r]) << "]\n";
  o << "    - [0, 0, 0, 1]\n";
  return o.str();
}

void write_calibration(const std::string& path, const Sensor& sensor) {
  std::ofstream out(path);
  if (!out) throw ConfigError(path + ": cannot write file");
  out << calibration_yaml(sensor);
  if (!out) throw ConfigError(path + ": write failed");
}

}  // namespace cellwatch
