#include "sensors/shape.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "sensors/config_error.h"
#include "sensors/raycast_scene.h"

namespace cellwatch {

namespace {

// Closest point to p on triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + (vb * denom) * ab + (vc * denom) * ac;
}

// Solid angle of triangle abc seen from p (Van Oosterom & Strackee), signed by winding.
double solid_angle(const Vec3& p, const Vec3& a0, const Vec3& b0, const Vec3& c0) {
  const Vec3 a = a0 - p, b = b0 - p, c = c0 - p;
  const double la = norm(a), lb = norm(b), lc = norm(c);
  const double num = dot(a, cross(b, c));
  const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
  return 2 * std::atan2(num, den);
}

double mesh_signed_distance(const TriangleMesh& m, const Vec3& p) {
  double d2 = Aabb::kInf, winding = 0;
  for (const auto& t : m.triangles) {
    const Vec3& a = m.vertices[t[0]];
    const Vec3& b = m.vertices[t[1]];
    const Vec3& c = m.vertices[t[2]];
    d2 = std::min(d2, squared_norm(p - closest_on_triangle(p, a, b, c)));
    winding += solid_angle(p, a, b, c);
  }
  const double d = std::sqrt(d2);
  return winding / (4 * std::numbers::pi) > 0.5 ? -d : d;
}

}  // namespace

Vec3 volume_centroid(const TriangleMesh& m) {
  double volume = 0;
  Vec3 moment;
  Aabb box;
  for (const Vec3& v : m.vertices) box.extend(v);
  const Vec3 o = box.center();  // reference point near the mesh: less cancellation
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]] - o, b = m.vertices[t[1]] - o, c = m.vertices[t[2]] - o;
    const double v = dot(a, cross(b, c)) / 6;
    volume += v;
    moment += v * (a + b + c) / 4;
  }
  const double scale = box.empty() ? 0 : box.volume();
  if (!(std::fabs(volume) > 1e-9 * scale)) return o;
  return o + moment / volume;
}

const char* to_string(ShapeType type) {
  switch (type) {
    case ShapeType::box:
      return "box";
    case ShapeType::sphere:
      return "sphere";
    case ShapeType::cylinder:
      return "cylinder";
    case ShapeType::capsule:
      return "capsule";
    case ShapeType::mesh:
      return "mesh";
  }
  return "?";
}

Shape Shape::box(const Vec3& size) {
  Shape s;
  s.type = ShapeType::box;
  s.size = size;
  return s;
}

Shape Shape::sphere(double radius) {
  Shape s;
  s.type = ShapeType::sphere;
  s.radius = radius;
  return s;
}

Shape Shape::cylinder(double radius, double height) {
  Shape s;
  s.type = ShapeType::cylinder;
  s.radius = radius;
  s.length = height;
  return s;
}

Shape Shape::capsule(double radius, double length) {
  Shape s;
  s.type = ShapeType::capsule;
  s.radius = radius;
  s.length = length;
  return s;
}

Shape Shape::from_mesh(std::shared_ptr<const TriangleMesh> mesh) {
  if (!mesh || mesh->vertices.empty() || mesh->triangles.empty()) throw ConfigError("mesh has no triangles");
  const int nv = static_cast<int>(mesh->vertices.size());
  for (const auto& t : mesh->triangles)
    for (int k : t)
      if (k < 0 || k >= nv)
        throw ConfigError("mesh triangle index " + std::to_string(k) + " outside [0, " + std::to_string(nv) + ")");
  Shape s;
  s.type = ShapeType::mesh;
  s.mesh = std::move(mesh);
  return s;
}

Aabb Shape::bounds() const {
  switch (type) {
    case ShapeType::box:
      return Aabb::from_center_size({}, size);
    case ShapeType::sphere:
      return Aabb::from_center_size({}, Vec3{2 * radius, 2 * radius, 2 * radius});
    case ShapeType::cylinder:
      return Aabb::from_center_size({}, Vec3{2 * radius, 2 * radius, length});
    case ShapeType::capsule:
      return Aabb::from_center_size({}, Vec3{2 * radius, 2 * radius, length + 2 * radius});
    case ShapeType::mesh: {
      Aabb b;
      for (const Vec3& v : mesh->vertices) b.extend(v);
      return b;
    }
  }
  return {};
}

double Shape::volume() const {
  constexpr double pi = std::numbers::pi;
  switch (type) {
    case ShapeType::box:
      return size.x * size.y * size.z;
    case ShapeType::sphere:
      return 4.0 / 3.0 * pi * radius * radius * radius;
    case ShapeType::cylinder:
      return pi * radius * radius * length;
    case ShapeType::capsule:
      return pi * radius * radius * length + 4.0 / 3.0 * pi * radius * radius * radius;
    case ShapeType::mesh: {
      double v = 0;
      for (const auto& t : mesh->triangles)
        v += dot(mesh->vertices[t[0]], cross(mesh->vertices[t[1]], mesh->vertices[t[2]]));
      return v / 6;
    }
  }
  return 0;
}

double Shape::signed_distance(const Vec3& p) const {
  switch (type) {
    case ShapeType::box: {
      const Vec3 q{std::fabs(p.x) - size.x / 2, std::fabs(p.y) - size.y / 2, std::fabs(p.z) - size.z / 2};
      return norm(cwise_max(q, Vec3{})) + std::min(std::max({q.x, q.y, q.z}), 0.0);
    }
    case ShapeType::sphere:
      return norm(p) - radius;
    case ShapeType::cylinder: {
      const double dr = std::hypot(p.x, p.y) - radius, dz = std::fabs(p.z) - length / 2;
      return std::min(std::max(dr, dz), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    }
    case ShapeType::capsule: {
      const double z = std::clamp(p.z, -length / 2, length / 2);
      return norm(p - Vec3{0, 0, z}) - radius;
    }
    case ShapeType::mesh:
      return mesh_signed_distance(*mesh, p);
  }
  return Aabb::kInf;
}

void Shape::sample_interior(std::mt19937_64& rng, int n, std::vector<Vec3>& out) const {
  const Aabb b = bounds();
  std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y), uz(b.min.z, b.max.z);
  // Every solid here fills a fair fraction of its bounds (at least pi/6 for primitives); the cap only
  // stops degenerate (zero-volume) meshes from looping forever.
  const long max_attempts = 10000L * std::max(n, 1);
  for (long attempt = 0, found = 0; found < n && attempt < max_attempts; ++attempt) {
    const Vec3 p{ux(rng), uy(rng), uz(rng)};
    if (contains(p)) {
      out.push_back(p);
      ++found;
    }
  }
}

Aabb transformed_bounds(const Aabb& b, const Pose& X) {
  Aabb w;
  if (b.empty()) return w;
  for (int i = 0; i < 8; ++i)
    w.extend(X * Vec3{(i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z});
  return w;
}

Aabb PlacedShape::bounds_W() const { return transformed_bounds(shape.bounds(), X_WP); }

int Shape::add_to(RaycastScene& scene, int id) const {
  switch (type) {
    case ShapeType::box:
      return scene.add_box(size, id);
    case ShapeType::sphere:
      return scene.add_sphere(radius, id);
    case ShapeType::cylinder:
      return scene.add_cylinder(radius, length, id);
    case ShapeType::capsule:
      return scene.add_capsule(radius, length, id);
    case ShapeType::mesh:
      return scene.add_mesh(mesh->vertices, mesh->triangles, id);
  }
  return -1;
}

}  // namespace cellwatch
