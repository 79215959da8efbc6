#include "tests/kernels/hull_checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>
#include <tuple>

namespace cellwatch::testing {

void expect_faces_ccw(const ConvexPolytope& p) {
  const auto v = p.vertices();
  for (int f = 0; f < p.face_count(); ++f) {
    const auto idx = p.face(f);
    Vec3 n;
    for (size_t k = 0; k < idx.size(); ++k) n += cross(v[idx[k]], v[idx[(k + 1) % idx.size()]]);
    EXPECT_GT(dot(n, p.plane(f).normal), 0) << "face " << f;
  }
}

void expect_contains_all(const ConvexPolytope& p, std::span<const Vec3> points) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const Vec3& q : points) worst = std::max(worst, p.max_plane_distance(q));
  EXPECT_LE(worst, 0.0);
}

void expect_vertices_are_inputs(const ConvexPolytope& p, std::span<const Vec3> points) {
  std::set<std::tuple<double, double, double>> in;
  for (const Vec3& q : points) in.insert({q.x, q.y, q.z});
  for (const Vec3& v : p.vertices()) EXPECT_TRUE(in.count({v.x, v.y, v.z})) << v.x << " " << v.y << " " << v.z;
}

double scale_of(std::span<const Vec3> points) {
  Aabb b;
  for (const Vec3& p : points) b.extend(p);
  return std::max({norm(b.size()), std::fabs(b.center().x), std::fabs(b.center().y), std::fabs(b.center().z), 1e-3});
}

}  // namespace cellwatch::testing
