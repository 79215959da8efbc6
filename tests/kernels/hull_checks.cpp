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

QhullHull expect_is_the_hull(const ConvexPolytope& hull, std::span<const Vec3> points) {
  const double scale = scale_of(points);
  EXPECT_EQ(hull.validate(1e-11 * scale), "");
  expect_contains_all(hull, points);
  expect_vertices_are_inputs(hull, points);
  expect_faces_ccw(hull);
  const QhullHull oracle = qhull_hull(points);
  const double slack = 1e-9 * oracle.volume + 1e-15 * scale * scale * scale;
  EXPECT_GE(hull.volume(), oracle.volume - slack);
  EXPECT_LE(hull.volume(), oracle.volume + slack);
  const QhullHull own_vertices = qhull_hull(hull.vertices());
  double worst = -1;
  for (const Vec3& p : points) worst = std::max(worst, max_plane_distance(own_vertices.planes, p));
  EXPECT_LE(worst, 1e-12 * scale);
  return oracle;
}

}  // namespace cellwatch::testing
