// A calibrated pinhole depth sensor: resolution, intrinsics, depth convention, valid range, pose.
//
// Conventions (OpenCV / ROS camera_info):
// - Sensor frame S: +z is the optical axis, +x points right in the image, +y down. X_WS is the
//   sensor's pose in the world (p_W = X_WS * p_S); the optical centre is X_WS.t.
// - Pixel (u, v) is column u, row v. Its centre sits at continuous image coordinates (u, v) and its
//   footprint is the square [u-0.5, u+0.5] x [v-0.5, v+0.5]; the footprints tile the aperture
//   [-0.5, width-0.5] x [-0.5, height-0.5]. Image coordinates (x, y) see the ray through
//   ((x - cx) / fx, (y - cy) / fy, 1) in S.
// - Depth: `radial` is the distance from the optical centre along the ray (time-of-flight cameras
//   such as the PMD of the paper measure this); `planar` is the z coordinate in S (Kinect,
//   RealSense). Range along the unit ray = depth * range_factor (1 for radial, 1/cos of the angle
//   to the optical axis for planar).
// - Valid range [min_range, max_range] is in the sensor's depth convention.
//
// Everything per pixel is precomputed at construction (ray grids, frustum); queries are const and
// safe to call from several threads.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "kernels/convex_polytope.h"
#include "kernels/pose.h"
#include "kernels/vec3.h"

namespace cellwatch {

enum class DepthKind { radial, planar };
const char* to_string(DepthKind kind);

struct Intrinsics {
  double fx = 0, fy = 0;  // focal lengths, pixels
  double cx = 0, cy = 0;  // principal point, image coordinates (pixel centres are integers)

  // Principal point in the image centre, cx = (width-1)/2, cy = (height-1)/2, and focal lengths
  // fx = width / (2 tan(fov_x/2)), fy = height / (2 tan(fov_y/2)), so the pixel footprints exactly
  // tile the aperture angles. Throws ConfigError for angles outside (0, 180) degrees.
  static Intrinsics from_fov(int width, int height, double fov_x_deg, double fov_y_deg);
  // Square pixels (fy = fx): the vertical angle follows from the horizontal one and the aspect.
  static Intrinsics from_fov(int width, int height, double fov_x_deg);

  friend bool operator==(const Intrinsics&, const Intrinsics&) = default;
};

// Unit ray directions on a grid of image points, structure of arrays (float, for the per-pixel
// kernels). Element (i, j) is at index j * columns + i.
struct RayGrid {
  int columns = 0, rows = 0;
  std::vector<float> x_S, y_S, z_S;  // unit direction in the sensor frame
  std::vector<float> x_W, y_W, z_W;  // the same direction in the world frame
  std::vector<float> range_factor;   // range along the unit ray per metre of depth

  size_t size() const { return x_S.size(); }
  size_t index(int i, int j) const {
    return static_cast<size_t>(j) * static_cast<size_t>(columns) + static_cast<size_t>(i);
  }
  Vec3 direction_S(int i, int j) const {
    const size_t k = index(i, j);
    return {x_S[k], y_S[k], z_S[k]};
  }
  Vec3 direction_W(int i, int j) const {
    const size_t k = index(i, j);
    return {x_W[k], y_W[k], z_W[k]};
  }
};

class Sensor {
 public:
  struct Config {
    std::string name;
    int width = 0, height = 0;
    Intrinsics intrinsics;
    DepthKind depth_kind = DepthKind::radial;
    double min_range = 0, max_range = 0;  // metres, in the depth convention
    Pose X_WS;
  };

  // Validates and precomputes. Throws ConfigError naming the sensor for a name that is empty or not
  // a plain file name (letters, digits, '_', '-', '.'; not starting with '.'), a bad resolution (< 1 or
  // > 16384 per side, or more than kMaxSensorPixels in all: sensors/sensor_limits.h), non-positive
  // or non-finite focal length, non-finite principal point, ranges that are
  // not 0 < min_range < max_range (finite), a non-finite pose or a rotation that is not orthonormal
  // (Mat3::orthonormality_error > kMaxOrthonormalityError).
  explicit Sensor(Config config);

  static constexpr double kMaxOrthonormalityError = 1e-6;

  // The same camera watched in k x k pixel blocks (kernels/depth_pool.h): resolution / k, and
  // intrinsics such that pooled pixel (u, v)'s footprint is exactly the union of the footprints of
  // pixels (k u .. k u + k - 1, k v .. k v + k - 1): fx / k, fy / k, cx' = (cx - (k - 1) / 2) / k.
  // Same name, pose, depth convention and range. Throws ConfigError naming the sensor when k < 1
  // or the resolution is not a multiple of k. pooled(1) is a copy.
  Sensor pooled(int k) const;
  // Why pooled(k) would throw (its message without the sensor's name), or empty.
  std::string pool_error(int k) const;

  const Config& config() const { return config_; }
  const std::string& name() const { return config_.name; }
  int width() const { return config_.width; }
  int height() const { return config_.height; }
  int pixel_count() const { return config_.width * config_.height; }
  const Intrinsics& intrinsics() const { return config_.intrinsics; }
  DepthKind depth_kind() const { return config_.depth_kind; }
  double min_range() const { return config_.min_range; }
  double max_range() const { return config_.max_range; }
  const Pose& X_WS() const { return config_.X_WS; }
  const Pose& X_SW() const { return X_SW_; }
  const Vec3& origin_W() const { return config_.X_WS.t; }

  // Pixel-centre rays: width x height, element (u, v) through image point (u, v).
  const RayGrid& center_rays() const { return center_rays_; }
  // Footprint-corner rays: (width+1) x (height+1), element (i, j) through image point
  // (i - 0.5, j - 0.5); pixel (u, v)'s footprint is bounded by corners (u, v) .. (u+1, v+1).
  const RayGrid& corner_rays() const { return corner_rays_; }

  // Unit ray through image point (x, y), sensor frame, in double precision.
  Vec3 ray_S(double x, double y) const;
  // Range along the unit ray per metre of depth at image point (x, y).
  double range_factor(double x, double y) const;

  // Projects p_W: image coordinates (u, v) and depth in this sensor's convention. Returns false
  // (outputs unspecified) when p is not strictly in front of the sensor plane (z_S <= 0).
  bool project(const Vec3& p_W, double& u, double& v, double& depth) const;
  // The point at image point (u, v) with the given depth (in this sensor's convention).
  Vec3 point_S(double u, double v, double depth) const;
  Vec3 point_W(double u, double v, double depth) const { return config_.X_WS * point_S(u, v, depth); }

  // Image point inside the aperture (the union of pixel footprints, boundary included).
  bool in_aperture(double u, double v) const {
    return u >= -0.5 && v >= -0.5 && u <= config_.width - 0.5 && v <= config_.height - 0.5;
  }
  bool in_range(double depth) const { return depth >= config_.min_range && depth <= config_.max_range; }
  // The longest range along a ray to a point of V: max_range for radial sensors,
  // max_range / cos(theta_max) for planar ones (theta_max: see frustum()).
  double max_ray_range() const { return max_ray_range_; }
  // p_W projects into the aperture with a depth in range: p is in the visible volume V.
  bool sees(const Vec3& p_W) const;

  // The visible volume V as a convex polytope in the world frame: the pyramid over the aperture
  // with planar caps. Planar sensors: exactly {p : sees(p)} (caps z_S = min_range, max_range).
  // Radial sensors: the range shell is spherical, so V is not a polytope; frustum() is the
  // smallest superset with caps perpendicular to the optical axis: near cap at
  // z_S = min_range * cos(theta_max) (theta_max = largest angle between the optical axis and the
  // aperture, at an image corner), far cap at z_S = max_range. sees(p) implies frustum contains p.
  const ConvexPolytope& frustum() const { return frustum_; }
  // The same pyramid over the outermost pixel centres instead of the aperture: the part of V
  // where every point lies between pixel-centre rays. In the half-footprint strip beyond the
  // outermost centres nothing samples the outer side, so footprint dilation cannot bound what
  // the border pixels miss there: the surveilled space is built from this one.
  const ConvexPolytope& sampled_frustum() const { return sampled_frustum_; }

 private:
  void fill_grid(RayGrid& grid, int columns, int rows, double offset) const;
  void build_frustum(double inset, ConvexPolytope& out);

  Config config_;
  Pose X_SW_;
  RayGrid center_rays_;
  RayGrid corner_rays_;
  ConvexPolytope frustum_, sampled_frustum_;
  double max_ray_range_ = 0;
};

}  // namespace cellwatch
