#include "sensors/pose_config.h"

#include <cmath>
#include <sstream>

#include "sensors/config_error.h"
#include "sensors/look_at.h"
#include "sensors/sensor.h"

namespace cellwatch {

namespace {

Pose read_matrix(const ConfigNode& m) {
  std::vector<double> v;
  if (m.is_sequence() && m.size() == 4 && m[0].is_sequence()) {
    for (size_t r = 0; r < 4; ++r) {
      const auto row = m[r].as_doubles(4);
      v.insert(v.end(), row.begin(), row.end());
    }
  } else if (m.is_sequence() && m.size() == 16) {
    v = m.as_doubles(16);
  } else {
    m.fail("expected a 4x4 matrix (4 rows of 4 numbers, or 16 numbers row-major), got " + m.text());
  }
  if (std::fabs(v[12]) > 1e-9 || std::fabs(v[13]) > 1e-9 || std::fabs(v[14]) > 1e-9 || std::fabs(v[15] - 1) > 1e-9)
    m.fail("last row must be [0, 0, 0, 1], got " + m.text());
  Pose X;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.R.m[r][c] = v[static_cast<size_t>(4 * r + c)];
    X.t[r] = v[static_cast<size_t>(4 * r + 3)];
  }
  const double err = X.R.orthonormality_error();
  if (!(err <= Sensor::kMaxOrthonormalityError)) {
    std::ostringstream s;
    s << "rotation is not orthonormal (|R^T R - I|, |det R - 1| up to " << err << "), got " << m.text();
    m.fail(s.str());
  }
  return X;
}

}  // namespace

Pose read_pose(const ConfigNode& node) {
  if (!node.is_map())
    node.fail(node.exists() ? "expected a map {position, look_at | rpy} or {matrix}, got " + node.text()
                            : "missing (expected a pose)");
  node.check_keys({"position", "look_at", "up", "rpy", "matrix"});
  if (node.has("matrix")) {
    for (const char* k : {"position", "look_at", "up", "rpy"})
      if (node.has(k)) node[k].fail("give either matrix or position with look_at/rpy, not both");
    return read_matrix(node["matrix"]);
  }
  const Vec3 position = node["position"].as_vec3();
  if (node.has("look_at")) {
    if (node.has("rpy")) node["rpy"].fail("give either look_at or rpy, not both");
    const Vec3 target = node["look_at"].as_vec3();
    const Vec3 up = node.has("up") ? node["up"].as_vec3() : Vec3{0, 0, 1};
    try {
      return look_at(position, target, up);
    } catch (const ConfigError& e) {
      (node.has("up") ? node["up"] : node["look_at"])
          .fail(std::string(e.what()) + " (look_at " + node["look_at"].text() + ", position " +
                node["position"].text() + ")");
    }
  }
  if (node.has("up")) node["up"].fail("up is only meaningful with look_at");
  const Vec3 rpy = node.has("rpy") ? node["rpy"].as_vec3() : Vec3{};
  return Pose::from_rpy(position, rpy);
}

}  // namespace cellwatch
