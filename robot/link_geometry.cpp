#include "robot/link_geometry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

namespace cellwatch {

void append_conservative_points(const Shape& shape, const Pose& X, std::vector<Vec3>& out) {
  switch (shape.type) {
    case ShapeType::box: {
      const Vec3 h = 0.5 * shape.size;
      for (int i = 0; i < 8; ++i) out.push_back(X * Vec3{(i & 1) ? h.x : -h.x, (i & 2) ? h.y : -h.y, (i & 4) ? h.z : -h.z});
      return;
    }
    case ShapeType::cylinder: {
      // Vertices at radius / cos(pi / n) put every edge of the n-gon tangent to the circle.
      const double rc = shape.radius / std::cos(std::numbers::pi / kCylinderSegments);
      for (int i = 0; i < kCylinderSegments; ++i) {
        const double a = 2 * std::numbers::pi * (i + 0.5) / kCylinderSegments;
        for (const double z : {-0.5 * shape.length, 0.5 * shape.length})
          out.push_back(X * Vec3{rc * std::cos(a), rc * std::sin(a), z});
      }
      return;
    }
    case ShapeType::sphere:
    case ShapeType::capsule: {
      const double h = shape.type == ShapeType::capsule ? 0.5 * shape.length : 0;
      for (const Vec3& c : unit_ball_cover(kSphereSubdivisions).vertices)
        for (const double z : {-h, h}) {
          out.push_back(X * (shape.radius * c + Vec3{0, 0, z}));
          if (h == 0) break;
        }
      return;
    }
    case ShapeType::mesh:
      for (const Vec3& v : shape.mesh->vertices) out.push_back(X * v);
      return;
  }
}

namespace {

BallCover make_ball_cover(int subdivisions) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (Vec3& p : v) p = normalized(p);
  std::vector<std::array<int, 3>> t = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back(normalized(v[a] + v[b]));
      const int id = static_cast<int>(v.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(4 * t.size());
    for (const auto& [a, b, c] : t) {
      const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    t = std::move(next);
  }
  // Inradius: the nearest face plane. Scaling by its inverse puts every face plane at distance >= 1.
  double inradius = 1;
  for (const auto& [a, b, c] : t) {
    const Vec3 n = normalized(cross(v[b] - v[a], v[c] - v[a]));
    inradius = std::min(inradius, dot(n, v[a]));
  }
  // Rounding: shrink the inradius estimate a little so the scaled faces are surely outside the ball.
  inradius *= 1 - 1e-12;
  BallCover cover;
  cover.circumradius = 1 / inradius;
  for (Vec3& p : v) p *= cover.circumradius;
  cover.vertices = std::move(v);
  cover.triangles = std::move(t);
  return cover;
}

}  // namespace

const BallCover& unit_ball_cover(int subdivisions) {
  // Built once per level; levels beyond 4 (5k faces) are never useful here.
  static const std::array<BallCover, 5> covers = {make_ball_cover(0), make_ball_cover(1), make_ball_cover(2),
                                                  make_ball_cover(3), make_ball_cover(4)};
  return covers[std::clamp(subdivisions, 0, 4)];
}

HullStatus link_hull(std::span<const CollisionShape> shapes, ConvexPolytope& out) {
  std::vector<Vec3> points;
  for (const CollisionShape& s : shapes) append_conservative_points(s.shape, s.X_LS, points);
  if (points.empty()) {
    out.clear();
    return HullStatus::empty_input;
  }
  return convex_hull(points, out);
}

HullStatus inflate(const ConvexPolytope& p, double margin, ConvexPolytope& out, int subdivisions) {
  if (p.empty()) {
    out.clear();
    return HullStatus::empty_input;
  }
  if (margin == 0) {
    out = p;
    return HullStatus::ok;
  }
  const BallCover& cover = unit_ball_cover(subdivisions);
  std::vector<Vec3> points;
  points.reserve(p.vertices().size() * cover.vertices.size());
  for (const Vec3& v : p.vertices())
    for (const Vec3& c : cover.vertices) points.push_back(v + margin * c);
  return convex_hull(points, out);
}

HullStatus simplify_hull(const ConvexPolytope& p, double tolerance, ConvexPolytope& out, double& deviation) {
  deviation = 0;
  const auto v = p.vertices();
  if (v.empty()) {
    out.clear();
    return HullStatus::empty_input;
  }
  // Farthest-point sampling from the first vertex: distance[i] = distance of v[i] to its nearest
  // representative so far.
  std::vector<double> distance(v.size(), Aabb::kInf);
  std::vector<Vec3> reps;
  size_t next = 0;
  for (;;) {
    const Vec3 rep = v[next];
    reps.push_back(rep);
    deviation = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      distance[i] = std::min(distance[i], norm(v[i] - rep));
      if (distance[i] > deviation) {
        deviation = distance[i];
        next = i;
      }
    }
    if (deviation <= tolerance) break;
  }
  return convex_hull(reps, out);
}

double inflation_excess_bound(double margin, int subdivisions) {
  return margin * (unit_ball_cover(subdivisions).circumradius - 1);
}

double ball_sum_volume(const ConvexPolytope& p, double s) {
  if (p.empty()) return 4.0 / 3.0 * std::numbers::pi * s * s * s;
  const auto v = p.vertices();
  double area = 0;
  std::map<std::pair<int, int>, int> edge_face;  // directed edge -> face
  for (int f = 0; f < p.face_count(); ++f) {
    const auto idx = p.face(f);
    Vec3 twice_area;
    for (size_t k = 0; k < idx.size(); ++k) {
      const int a = idx[k], b = idx[(k + 1) % idx.size()];
      twice_area += cross(v[a], v[b]);
      edge_face[{a, b}] = f;
    }
    area += 0.5 * norm(twice_area);
  }
  double mean_curvature = 0;
  for (const auto& [edge, f] : edge_face) {
    if (edge.first > edge.second) continue;  // each undirected edge once
    const auto twin = edge_face.find({edge.second, edge.first});
    if (twin == edge_face.end()) continue;
    const double c = std::clamp(dot(p.plane(f).normal, p.plane(twin->second).normal), -1.0, 1.0);
    mean_curvature += 0.5 * norm(v[edge.second] - v[edge.first]) * std::acos(c);
  }
  return p.volume() + area * s + mean_curvature * s * s + 4.0 / 3.0 * std::numbers::pi * s * s * s;
}

}  // namespace cellwatch
