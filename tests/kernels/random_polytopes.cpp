#include "tests/kernels/random_polytopes.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "kernels/convex_hull.h"

namespace cellwatch::testing {

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Vec3 uniform_in_box(Rng& rng, const Aabb& box) {
  return {uniform(rng, box.min.x, box.max.x), uniform(rng, box.min.y, box.max.y), uniform(rng, box.min.z, box.max.z)};
}

Vec3 uniform_on_sphere(Rng& rng) {
  std::normal_distribution<double> g;
  Vec3 v{g(rng), g(rng), g(rng)};
  while (squared_norm(v) < 1e-12) v = {g(rng), g(rng), g(rng)};
  return normalized(v);
}

Mat3 random_rotation(Rng& rng) {
  return Mat3::from_axis_angle(uniform_on_sphere(rng), uniform(rng, 0, 2 * std::numbers::pi));
}

std::vector<Vec3> sphere_cloud(Rng& rng, int n, const Vec3& centre, double radius) {
  std::vector<Vec3> pts(n);
  for (Vec3& p : pts) p = centre + radius * uniform_on_sphere(rng);
  return pts;
}

std::vector<Vec3> cube_cloud(Rng& rng, int n, const Vec3& centre, double half_size) {
  const Mat3 R = random_rotation(rng);
  std::vector<Vec3> pts(n);
  const Aabb box = Aabb::from_center_size({}, {2 * half_size, 2 * half_size, 2 * half_size});
  for (Vec3& p : pts) p = centre + R * uniform_in_box(rng, box);
  return pts;
}

std::vector<Vec3> flat_cloud(Rng& rng, int n, const Vec3& centre, double radius, double relative_thickness) {
  const Mat3 R = random_rotation(rng);
  const double ry = radius * uniform(rng, 0.3, 1.0);
  std::vector<Vec3> pts(n);
  for (Vec3& p : pts) {
    const double a = uniform(rng, 0, 2 * std::numbers::pi), r = std::sqrt(uniform(rng, 0, 1));
    const Vec3 local{radius * r * std::cos(a), ry * r * std::sin(a),
                     radius * relative_thickness * uniform(rng, -0.5, 0.5)};
    p = centre + R * local;
  }
  return pts;
}

ConvexPolytope hull_of(const std::vector<Vec3>& points) {
  ConvexPolytope p;
  const HullStatus s = convex_hull(points, p);
  if (s != HullStatus::ok) throw std::runtime_error(std::string("test hull: ") + to_string(s));
  return p;
}

ConvexPolytope random_box(Rng& rng, const Vec3& centre, double max_size) {
  const Vec3 size{uniform(rng, 0.1, 1) * max_size, uniform(rng, 0.1, 1) * max_size, uniform(rng, 0.1, 1) * max_size};
  return ConvexPolytope::box(Pose{random_rotation(rng), centre}, size);
}

ConvexPolytope random_polytope(Rng& rng, const Vec3& centre, double size, Shape shape) {
  const int n = static_cast<int>(uniform(rng, 8, 160));
  switch (shape) {
    case Shape::box: return random_box(rng, centre, size);
    case Shape::sphere_hull: return hull_of(sphere_cloud(rng, n, centre, 0.5 * size * uniform(rng, 0.3, 1)));
    case Shape::cube_hull: return hull_of(cube_cloud(rng, n, centre, 0.5 * size * uniform(rng, 0.3, 1)));
    case Shape::flat_hull:
      return hull_of(flat_cloud(rng, n, centre, 0.5 * size * uniform(rng, 0.3, 1), uniform(rng, 0.01, 0.2)));
  }
  return {};
}

ConvexPolytope random_polytope(Rng& rng, const Vec3& centre, double size) {
  return random_polytope(rng, centre, size, static_cast<Shape>(std::uniform_int_distribution<int>(0, 3)(rng)));
}

ConvexPolytope grid_box(Rng& rng) {
  auto q = [&](double lo, double hi) { return 0.5 * std::floor(uniform(rng, 2 * lo, 2 * hi)); };
  const Vec3 lo{q(-2, 2), q(-2, 2), q(-2, 2)};
  return ConvexPolytope::box(Aabb::from_min_max(lo, lo + Vec3{q(1, 4.99), q(1, 4.99), q(1, 4.99)}));
}

double surface_area(const ConvexPolytope& p) {
  double area = 0;
  const auto v = p.vertices();
  for (const auto& t : p.triangles()) area += 0.5 * norm(cross(v[t[1]] - v[t[0]], v[t[2]] - v[t[0]]));
  return area;
}

std::vector<Vec3> surface_samples(Rng& rng, const ConvexPolytope& p, int n) {
  const auto v = p.vertices();
  const auto tris = p.triangles();
  std::vector<double> cumulative;
  double area = 0;
  for (const auto& t : tris) {
    area += 0.5 * norm(cross(v[t[1]] - v[t[0]], v[t[2]] - v[t[0]]));
    cumulative.push_back(area);
  }
  std::vector<Vec3> out(v.begin(), v.end());
  for (int i = 0; i < n && area > 0; ++i) {
    const double pick = uniform(rng, 0, area);
    const size_t k = std::min(tris.size() - 1, static_cast<size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), pick) -
                                                                   cumulative.begin()));
    double r1 = uniform(rng, 0, 1), r2 = uniform(rng, 0, 1);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const auto& t = tris[k];
    out.push_back(v[t[0]] + r1 * (v[t[1]] - v[t[0]]) + r2 * (v[t[2]] - v[t[0]]));
  }
  return out;
}

ConvexPolytope translated(const ConvexPolytope& p, const Vec3& t) { return p.transformed(Pose::translation(t)); }

}  // namespace cellwatch::testing
