// Shared helpers of the robot tests: random directions, surface samples, pose comparison.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>
#include <vector>
#include <cmath>
#include <numbers>

#include "kernels/convex_polytope.h"
#include "kernels/pose.h"
#include "robot/link_geometry.h"
#include "robot/model_library.h"
#include "robot/robot_model.h"
#include "sensors/config_error.h"
#include "tests/support/errors.h"

namespace cellwatch::testing {

// The builtin Stäubli RX160, loaded once per test binary.
inline const RobotModel& rx160() {
  static const RobotModel m = load_builtin_robot("rx160");
  return m;
}

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    if (norm(v) > 1e-9) return normalized(v);
  }
}

// A uniformly random point of a uniformly chosen triangle of the mesh.
inline Vec3 random_surface_point(const TriangleMesh& m, std::mt19937_64& rng) {
  std::uniform_int_distribution<size_t> pick(0, m.triangles.size() - 1);
  std::uniform_real_distribution<double> u(0, 1);
  const auto& t = m.triangles[pick(rng)];
  double a = u(rng), b = u(rng);
  if (a + b > 1) a = 1 - a, b = 1 - b;
  const Vec3 p0 = m.vertices[t[0]], p1 = m.vertices[t[1]], p2 = m.vertices[t[2]];
  return p0 + a * (p1 - p0) + b * (p2 - p0);
}

// A random point of the shape's surface (capsules: of one of the spheres along its axis).
inline Vec3 random_point_of_shape(const Shape& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  switch (s.type) {
    case ShapeType::mesh: return random_surface_point(*s.mesh, rng);
    case ShapeType::sphere: return s.radius * random_unit(rng);
    case ShapeType::capsule: return Vec3{0, 0, 0.5 * s.length * u(rng)} + s.radius * random_unit(rng);
    case ShapeType::cylinder: {
      const double a = std::numbers::pi * u(rng);
      const bool cap = u(rng) > 0.5;
      const double r = cap ? s.radius * std::sqrt(std::abs(u(rng))) : s.radius;
      return {r * std::cos(a), r * std::sin(a), cap ? 0.5 * s.length * (u(rng) > 0 ? 1 : -1) : 0.5 * s.length * u(rng)};
    }
    case ShapeType::box: {
      Vec3 p{0.5 * s.size.x * u(rng), 0.5 * s.size.y * u(rng), 0.5 * s.size.z * u(rng)};
      const int axis = static_cast<int>(3 * (u(rng) + 1) / 2) % 3;
      p[axis] = 0.5 * s.size[axis] * (u(rng) > 0 ? 1 : -1);
      return p;
    }
  }
  return {};
}

inline TriangleMesh polytope_mesh(const ConvexPolytope& p) {
  TriangleMesh m;
  m.vertices.assign(p.vertices().begin(), p.vertices().end());
  p.triangulate(m.triangles);
  return m;
}

// Random joint values within the model's limits, clamped to [-pi, pi] for continuous joints.
inline std::vector<double> random_q(const RobotModel& m, std::mt19937_64& rng) {
  std::vector<double> q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const Joint& j = m.movable_joint(i);
    std::uniform_real_distribution<double> u(std::max(j.lower, -std::numbers::pi), std::min(j.upper, std::numbers::pi));
    q[i] = u(rng);
  }
  return q;
}


// Largest entry-wise difference of rotation plus translation distance.
inline double pose_error(const Pose& a, const Pose& b) {
  double e = norm(a.t - b.t);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(a.R.m[r][c] - b.R.m[r][c]));
  return e;
}

inline std::string pose_text(const Pose& X) {
  const Vec3 rpy = X.R.to_rpy();
  return "t=(" + std::to_string(X.t.x) + ", " + std::to_string(X.t.y) + ", " + std::to_string(X.t.z) + ") rpy=(" +
         std::to_string(rpy.x) + ", " + std::to_string(rpy.y) + ", " + std::to_string(rpy.z) + ")";
}

#define EXPECT_POSE_NEAR(a, b, tol)                                                                   \
  EXPECT_LE(::cellwatch::testing::pose_error((a), (b)), (tol))                                        \
      << "got " << ::cellwatch::testing::pose_text(a) << "\nwant " << ::cellwatch::testing::pose_text(b)

}  // namespace cellwatch::testing
