#include "sensors/sensor.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <numbers>
#include <span>
#include <sstream>

#include "sensors/config_error.h"
#include "sensors/number_text.h"
#include "sensors/sensor_limits.h"

namespace cellwatch {

namespace {

[[noreturn]] void fail(const std::string& sensor, const std::string& what) {
  throw ConfigError("sensor '" + sensor + "': " + what);
}

double degrees_to_radians(double deg) { return deg * std::numbers::pi / 180.0; }

void check_fov(double deg, const char* which) {
  if (!(deg > 0 && deg < 180))
    throw ConfigError(std::string(which) + " field of view must be in (0, 180) degrees, got " + number_text(deg));
}

bool finite(const Pose& X) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!std::isfinite(X.R.m[i][j])) return false;
  return is_finite(X.t);
}

}  // namespace

const char* to_string(DepthKind kind) { return kind == DepthKind::radial ? "radial" : "planar"; }

Intrinsics Intrinsics::from_fov(int width, int height, double fov_x_deg, double fov_y_deg) {
  check_fov(fov_x_deg, "horizontal");
  check_fov(fov_y_deg, "vertical");
  Intrinsics k;
  k.fx = width / (2.0 * std::tan(degrees_to_radians(fov_x_deg) / 2));
  k.fy = height / (2.0 * std::tan(degrees_to_radians(fov_y_deg) / 2));
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

Intrinsics Intrinsics::from_fov(int width, int height, double fov_x_deg) {
  check_fov(fov_x_deg, "horizontal");
  const double half_y = std::atan(std::tan(degrees_to_radians(fov_x_deg) / 2) * height / width);
  return from_fov(width, height, fov_x_deg, 2 * half_y * 180.0 / std::numbers::pi);
}

std::string Sensor::pool_error(int k) const {
  const Config& c = config_;
  if (k >= 1 && c.width % k == 0 && c.height % k == 0) return {};
  return "pool " + std::to_string(k) + " must be >= 1 and divide the resolution " + std::to_string(c.width) + " x " +
         std::to_string(c.height);
}

Sensor Sensor::pooled(int k) const {
  const Config& c = config_;
  if (const std::string e = pool_error(k); !e.empty()) fail(c.name, e);
  Config p = c;
  p.width = c.width / k;
  p.height = c.height / k;
  const double shift = (k - 1) / 2.0;
  p.intrinsics = {c.intrinsics.fx / k, c.intrinsics.fy / k, (c.intrinsics.cx - shift) / k, (c.intrinsics.cy - shift) / k};
  return Sensor(std::move(p));
}

Sensor::Sensor(Config config) : config_(std::move(config)) {
  const Config& c = config_;
  const std::string& n = c.name;
  if (n.empty()) throw ConfigError("sensor: empty name");
  // Names become file names in frame sets and render output.
  const bool name_ok = n[0] != '.' && std::all_of(n.begin(), n.end(), [](char ch) {
                         return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
                       });
  if (!name_ok)
    throw ConfigError("sensor '" + n + "': name may only use letters, digits, '_', '-' and '.' (not first)");
  if (c.width < 1 || c.height < 1 || c.width > 16384 || c.height > 16384)
    fail(n, "resolution must be 1..16384 pixels per side, got " + std::to_string(c.width) + " x " +
                std::to_string(c.height));
  // Caught here, not as std::bad_alloc (or the OOM killer) while the ray grids are built; found by
  // fuzzing calibration files, whose loader did not check this (the scenario loader did).
  if (const std::string e = sensor_pixels_error(c.width, c.height); !e.empty()) fail(n, e);
  const Intrinsics& k = c.intrinsics;
  if (!(std::isfinite(k.fx) && k.fx > 0)) fail(n, "focal length fx must be positive, got " + number_text(k.fx));
  if (!(std::isfinite(k.fy) && k.fy > 0)) fail(n, "focal length fy must be positive, got " + number_text(k.fy));
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy))
    fail(n, "principal point must be finite, got (" + number_text(k.cx) + ", " + number_text(k.cy) + ")");
  if (!(std::isfinite(c.min_range) && std::isfinite(c.max_range) && c.min_range > 0 && c.max_range > c.min_range))
    fail(n, "range must satisfy 0 < min < max (finite), got [" + number_text(c.min_range) + ", " +
                number_text(c.max_range) + "]");
  if (!finite(c.X_WS)) fail(n, "pose has a non-finite entry");
  const double err = c.X_WS.R.orthonormality_error();
  if (!(err <= kMaxOrthonormalityError))
    fail(n, "pose rotation is not orthonormal (|R^T R - I|, |det R - 1| up to " + number_text(err) + ", allowed " +
                number_text(kMaxOrthonormalityError) + ")");

  X_SW_ = c.X_WS.inverse();
  fill_grid(center_rays_, c.width, c.height, 0.0);
  fill_grid(corner_rays_, c.width + 1, c.height + 1, -0.5);
  build_frustum(0.5, frustum_);
  build_frustum(0.0, sampled_frustum_);
}

Vec3 Sensor::ray_S(double x, double y) const {
  const Intrinsics& k = config_.intrinsics;
  return normalized(Vec3{(x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0});
}

double Sensor::range_factor(double x, double y) const {
  return config_.depth_kind == DepthKind::radial ? 1.0 : 1.0 / ray_S(x, y).z;
}

void Sensor::fill_grid(RayGrid& g, int columns, int rows, double offset) const {
  g.columns = columns;
  g.rows = rows;
  const size_t n = static_cast<size_t>(columns) * static_cast<size_t>(rows);
  for (auto* a : {&g.x_S, &g.y_S, &g.z_S, &g.x_W, &g.y_W, &g.z_W, &g.range_factor}) a->resize(n);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const size_t idx = g.index(i, j);
      const Vec3 d_S = ray_S(i + offset, j + offset);
      const Vec3 d_W = config_.X_WS.rotate(d_S);
      g.x_S[idx] = static_cast<float>(d_S.x);
      g.y_S[idx] = static_cast<float>(d_S.y);
      g.z_S[idx] = static_cast<float>(d_S.z);
      g.x_W[idx] = static_cast<float>(d_W.x);
      g.y_W[idx] = static_cast<float>(d_W.y);
      g.z_W[idx] = static_cast<float>(d_W.z);
      g.range_factor[idx] = static_cast<float>(config_.depth_kind == DepthKind::radial ? 1.0 : 1.0 / d_S.z);
    }
  }
}

bool Sensor::project(const Vec3& p_W, double& u, double& v, double& depth) const {
  const Vec3 p = X_SW_ * p_W;
  if (!(p.z > 0)) return false;
  const Intrinsics& k = config_.intrinsics;
  u = k.fx * p.x / p.z + k.cx;
  v = k.fy * p.y / p.z + k.cy;
  depth = config_.depth_kind == DepthKind::radial ? norm(p) : p.z;
  return true;
}

Vec3 Sensor::point_S(double u, double v, double depth) const {
  const Intrinsics& k = config_.intrinsics;
  const Vec3 d{(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0};
  return config_.depth_kind == DepthKind::radial ? depth * normalized(d) : depth * d;
}

bool Sensor::sees(const Vec3& p_W) const {
  double u, v, depth;
  return project(p_W, u, v, depth) && in_aperture(u, v) && in_range(depth);
}

void Sensor::build_frustum(double inset, ConvexPolytope& f) {
  const double w = config_.width, h = config_.height;
  // Corners in image coordinates, in order around the image: the aperture (inset 0.5) or the
  // outermost pixel centres (inset 0; a one-pixel-wide image keeps a tenth of a pixel).
  const double ix = w > 1 ? inset : std::max(inset, 0.05), iy = h > 1 ? inset : std::max(inset, 0.05);
  const double cx[4] = {-ix, w - 1 + ix, w - 1 + ix, -ix};
  const double cy[4] = {-iy, -iy, h - 1 + iy, h - 1 + iy};
  const Intrinsics& k = config_.intrinsics;
  Vec3 plane_point[4];  // corner on the plane z_S = 1
  double min_cos = 1;
  for (int i = 0; i < 4; ++i) {
    plane_point[i] = {(cx[i] - k.cx) / k.fx, (cy[i] - k.cy) / k.fy, 1.0};
    min_cos = std::min(min_cos, 1.0 / norm(plane_point[i]));
  }
  const double z_near = config_.depth_kind == DepthKind::radial ? config_.min_range * min_cos : config_.min_range;
  const double z_far = config_.max_range;
  if (inset == 0.5)
    max_ray_range_ = config_.depth_kind == DepthKind::radial ? config_.max_range : config_.max_range / min_cos;

  f.clear();
  f.reserve(8, 6, 24);
  for (int i = 0; i < 4; ++i) f.add_vertex(z_near * plane_point[i]);
  for (int i = 0; i < 4; ++i) f.add_vertex(z_far * plane_point[i]);
  // Adds a face with the given outward normal (through `on_plane`), ordering its vertices
  // counter-clockwise seen from outside.
  auto add = [&](std::array<int, 4> idx, const Vec3& normal, const Vec3& on_plane) {
    const auto v = f.vertices();
    if (dot(cross(v[idx[1]] - v[idx[0]], v[idx[2]] - v[idx[0]]), normal) < 0) std::reverse(idx.begin(), idx.end());
    f.add_face(std::span<const int>(idx.data(), idx.size()), Plane{normal, dot(normal, on_plane)});
  };
  add({0, 1, 2, 3}, {0, 0, -1}, {0, 0, z_near});
  add({4, 5, 6, 7}, {0, 0, 1}, {0, 0, z_far});
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    // Side plane through the optical centre and two adjacent corner rays; outward = away from the
    // other corners.
    Vec3 n = normalized(cross(plane_point[i], plane_point[j]));
    if (dot(n, plane_point[(i + 2) % 4]) > 0) n = -n;
    add({i, j, j + 4, i + 4}, n, Vec3{});
  }
  f.transform(config_.X_WS);
}

}  // namespace cellwatch
