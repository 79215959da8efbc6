// Rigid transforms. Name poses after the frames they relate: X_WS maps points in sensor frame S to
// world frame W (p_W = X_WS * p_S), and X_WA * X_AB = X_WB.
#pragma once

#include "kernels/vec3.h"

namespace cellwatch {

// Row-major 3x3 matrix.
struct Mat3 {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

  static Mat3 identity() { return {}; }
  static Mat3 from_columns(const Vec3& c0, const Vec3& c1, const Vec3& c2);
  // Roll about x, then pitch about y, then yaw about z (URDF convention: R = Rz(y) Ry(p) Rx(r)).
  static Mat3 from_rpy(double roll, double pitch, double yaw);
  // Rotation by `angle` about the unit vector `axis`.
  static Mat3 from_axis_angle(const Vec3& axis, double angle);

  Vec3 column(int c) const { return {m[0][c], m[1][c], m[2][c]}; }
  Vec3 row(int r) const { return {m[r][0], m[r][1], m[r][2]}; }
  Mat3 transposed() const;
  double determinant() const;
  // Largest deviation of R^T R from the identity, and of det(R) from 1.
  double orthonormality_error() const;
  // Roll, pitch, yaw with from_rpy(rpy) == *this (for a rotation matrix).
  Vec3 to_rpy() const;

  friend Vec3 operator*(const Mat3& a, const Vec3& v);
  friend Mat3 operator*(const Mat3& a, const Mat3& b);
};

struct Pose {
  Mat3 R;
  Vec3 t;

  static Pose identity() { return {}; }
  static Pose translation(const Vec3& t) { return {Mat3::identity(), t}; }
  static Pose from_rpy(const Vec3& position, const Vec3& rpy) {
    return {Mat3::from_rpy(rpy.x, rpy.y, rpy.z), position};
  }

  Vec3 operator*(const Vec3& p) const { return R * p + t; }
  Vec3 rotate(const Vec3& v) const { return R * v; }
  Pose operator*(const Pose& o) const { return {R * o.R, R * o.t + t}; }
  Pose inverse() const;
};

}  // namespace cellwatch
