#include "kernels/convex_polytope.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "kernels/plane_tests.h"

namespace cellwatch {

ConvexPolytope ConvexPolytope::box(const Aabb& b) {
  ConvexPolytope p;
  p.set_box(b);
  return p;
}

void ConvexPolytope::set_box(const Aabb& b) {
  clear();
  if (b.empty()) return;
  reserve(8, 6, 24);
  for (int i = 0; i < 8; ++i) {
    add_vertex({(i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z});
  }
  // Vertex i has bit 0 = x, bit 1 = y, bit 2 = z. Faces counter-clockwise seen from outside.
  add_face({0, 4, 6, 2}, Plane{{-1, 0, 0}, -b.min.x});
  add_face({1, 3, 7, 5}, Plane{{1, 0, 0}, b.max.x});
  add_face({0, 1, 5, 4}, Plane{{0, -1, 0}, -b.min.y});
  add_face({2, 6, 7, 3}, Plane{{0, 1, 0}, b.max.y});
  add_face({0, 2, 3, 1}, Plane{{0, 0, -1}, -b.min.z});
  add_face({4, 5, 7, 6}, Plane{{0, 0, 1}, b.max.z});
}

ConvexPolytope ConvexPolytope::box(const Pose& X_WB, const Vec3& size) {
  ConvexPolytope p = box(Aabb::from_center_size({}, size));
  p.transform(X_WB);
  return p;
}

void ConvexPolytope::triangulate(std::vector<std::array<int, 3>>& out) const {
  out.clear();
  for (int f = 0; f < face_count(); ++f) {
    const auto idx = face(f);
    for (size_t k = 1; k + 1 < idx.size(); ++k) out.push_back({idx[0], idx[k], idx[k + 1]});
  }
}

std::vector<std::array<int, 3>> ConvexPolytope::triangles() const {
  std::vector<std::array<int, 3>> t;
  triangulate(t);
  return t;
}

namespace {
// Signed volume and first moment of the cone from `apex` over every face (fan triangles).
template <typename F>
void for_each_tetrahedron(const ConvexPolytope& p, const Vec3& apex, F&& f) {
  const auto v = p.vertices();
  for (int i = 0; i < p.face_count(); ++i) {
    const auto idx = p.face(i);
    for (size_t k = 1; k + 1 < idx.size(); ++k) {
      const Vec3 a = v[idx[0]] - apex, b = v[idx[k]] - apex, c = v[idx[k + 1]] - apex;
      f(dot(a, cross(b, c)) / 6.0, a, b, c);
    }
  }
}
}  // namespace

double ConvexPolytope::volume() const {
  if (empty()) return 0;
  // Sum of pyramids from the box centre: face area (Newell, signed by the face's winding against
  // its normal) times the apex's height below the face. Unlike a fan of tetrahedra from the apex,
  // the round-off scales with the faces' own extents, so slivers a tolerance thin keep a volume of
  // the right sign.
  const Vec3 apex = bounds_.center();
  double vol = 0;
  for (int f = 0; f < face_count(); ++f) {
    const auto idx = face(f);
    const Vec3& o = vertices_[idx[0]];
    Vec3 twice_area;
    for (size_t k = 1; k + 1 < idx.size(); ++k) twice_area += cross(vertices_[idx[k]] - o, vertices_[idx[k + 1]] - o);
    const Vec3& n = planes_[f].normal;
    vol += dot(twice_area, n) * dot(n, o - apex) / 6.0;
  }
  return vol;
}

Vec3 ConvexPolytope::centroid() const {
  if (empty()) return {};
  const Vec3 apex = bounds_.center();
  double vol = 0;
  Vec3 moment;
  for_each_tetrahedron(*this, apex, [&](double tv, const Vec3& a, const Vec3& b, const Vec3& c) {
    vol += tv;
    moment += tv * (a + b + c) / 4.0;
  });
  if (!(vol > 0)) {  // degenerate: fall back to the vertex mean
    Vec3 mean;
    for (const Vec3& q : vertices_) mean += q;
    return mean / static_cast<double>(vertices_.size());
  }
  return apex + moment / vol;
}

bool ConvexPolytope::contains(const Vec3& p, double tolerance) const {
  return !empty() && within_planes(planes_, p, tolerance);
}

bool ConvexPolytope::contains(const ConvexPolytope& p, double tolerance) const {
  if (p.empty()) return true;
  if (empty()) return false;
  const Aabb box = bounds().inflated(tolerance);
  if (!box.contains(p.bounds().min) || !box.contains(p.bounds().max)) return false;
  if (box_within_planes(planes_, p.bounds(), tolerance)) return true;  // one pass, not one per vertex
  for (const Vec3& v : p.vertices())
    if (!contains(v, tolerance)) return false;
  return true;
}

double ConvexPolytope::max_plane_distance(const Vec3& p) const {
  if (empty()) return Aabb::kInf;
  double worst = -Aabb::kInf;
  for (const Plane& pl : planes_) worst = std::max(worst, pl.signed_distance(p));
  return worst;
}

void ConvexPolytope::transform(const Pose& X) {
  bounds_ = Aabb{};
  for (Vec3& v : vertices_) {
    v = X * v;
    bounds_.extend(v);
  }
  for (Plane& pl : planes_) {
    pl.normal = X.rotate(pl.normal);
    pl.offset += dot(pl.normal, X.t);
  }
}

ConvexPolytope ConvexPolytope::transformed(const Pose& X) const {
  ConvexPolytope p = *this;
  p.transform(X);
  return p;
}

std::string ConvexPolytope::validate(double tolerance) const {
  std::ostringstream why;
  if (empty()) return face_count() == 0 ? "" : "faces without vertices";
  const int nv = static_cast<int>(vertices_.size());
  std::map<std::pair<int, int>, int> edges;
  for (int f = 0; f < face_count(); ++f) {
    const auto idx = face(f);
    const Plane& pl = planes_[f];
    if (idx.size() < 3) why << "face " << f << " has " << idx.size() << " vertices; ";
    if (std::fabs(norm(pl.normal) - 1) > 1e-9) why << "face " << f << " normal not unit; ";
    for (size_t k = 0; k < idx.size(); ++k) {
      const int a = idx[k], b = idx[(k + 1) % idx.size()];
      if (a < 0 || a >= nv) {
        why << "face " << f << " index " << a << " out of range; ";
        continue;
      }
      if (std::fabs(pl.signed_distance(vertices_[a])) > tolerance)
        why << "vertex " << a << " off face " << f << " plane by " << pl.signed_distance(vertices_[a]) << "; ";
      ++edges[{a, b}];
    }
    for (int v = 0; v < nv; ++v) {
      if (pl.signed_distance(vertices_[v]) > tolerance)
        why << "vertex " << v << " outside face " << f << " by " << pl.signed_distance(vertices_[v]) << "; ";
    }
  }
  for (const auto& [e, n] : edges) {
    if (n != 1) why << "edge " << e.first << "->" << e.second << " used " << n << " times; ";
    const auto rev = edges.find({e.second, e.first});
    if (rev == edges.end() || rev->second != 1) why << "edge " << e.first << "->" << e.second << " has no twin; ";
  }
  const long euler = nv - static_cast<long>(edges.size() / 2) + face_count();
  if (euler != 2) why << "Euler characteristic " << euler << "; ";
  if (!(volume() > 0)) why << "volume " << volume() << "; ";
  return why.str();
}

void ConvexPolytope::clear() {
  vertices_.clear();
  face_indices_.clear();
  face_begin_.assign(1, 0);
  planes_.clear();
  bounds_ = Aabb{};
}

namespace {

// Capacity for at least n elements: half as much again (at least 16) when the buffer must grow.
template <class T>
void reserve_with_headroom(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(std::max<std::size_t>(n + n / 2, 16));
}

template <class T>
void assign_with_headroom(std::vector<T>& to, const std::vector<T>& from) {
  reserve_with_headroom(to, from.size());
  to.assign(from.begin(), from.end());
}

}  // namespace

ConvexPolytope& ConvexPolytope::operator=(const ConvexPolytope& other) {
  if (this == &other) return *this;
  assign_with_headroom(vertices_, other.vertices_);
  assign_with_headroom(face_indices_, other.face_indices_);
  assign_with_headroom(face_begin_, other.face_begin_);
  assign_with_headroom(planes_, other.planes_);
  bounds_ = other.bounds_;
  return *this;
}

void ConvexPolytope::reserve(int vertices, int faces, int face_indices) {
  reserve_with_headroom(vertices_, static_cast<std::size_t>(std::max(vertices, 0)));
  reserve_with_headroom(planes_, static_cast<std::size_t>(std::max(faces, 0)));
  reserve_with_headroom(face_begin_, static_cast<std::size_t>(std::max(faces, 0)) + 1);
  reserve_with_headroom(face_indices_, static_cast<std::size_t>(std::max(face_indices, 0)));
}

int ConvexPolytope::add_vertex(const Vec3& p) {
  vertices_.push_back(p);
  bounds_.extend(p);
  return static_cast<int>(vertices_.size()) - 1;
}

void ConvexPolytope::add_face(std::span<const int> indices, const Plane& plane) {
  face_indices_.insert(face_indices_.end(), indices.begin(), indices.end());
  face_begin_.push_back(static_cast<int>(face_indices_.size()));
  planes_.push_back(plane);
}

void ConvexPolytope::add_face(std::span<const int> indices) {
  Vec3 n, mean;
  for (size_t k = 0; k < indices.size(); ++k) {
    const Vec3& a = vertices_[indices[k]];
    const Vec3& b = vertices_[indices[(k + 1) % indices.size()]];
    n += Vec3{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
    mean += a;
  }
  n = normalized(n);
  mean /= static_cast<double>(indices.size());
  // The offset is the largest over the face's vertices, so that each lies inside its own plane.
  double offset = dot(n, mean);
  for (int i : indices) offset = std::max(offset, dot(n, vertices_[i]));
  add_face(indices, Plane{n, offset});
}

}  // namespace cellwatch
