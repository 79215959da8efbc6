#include "tests/kernels/polytope_oracles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "tests/kernels/qhull_oracle.h"

namespace cellwatch::testing {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> flatten(std::span<const Vec3> points) {
  std::vector<double> c;
  c.reserve(3 * points.size());
  for (const Vec3& p : points) c.insert(c.end(), {p.x, p.y, p.z});
  return c;
}

std::vector<std::pair<int, int>> edges_of(const ConvexPolytope& p) {
  std::set<std::pair<int, int>> e;
  for (int f = 0; f < p.face_count(); ++f) {
    const auto idx = p.face(f);
    for (size_t k = 0; k < idx.size(); ++k) {
      const int a = idx[k], b = idx[(k + 1) % idx.size()];
      e.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return {e.begin(), e.end()};
}
}  // namespace

QhullHull qhull_hull(std::span<const Vec3> points) {
  const qhull::Hull q = qhull::hull(flatten(points));
  QhullHull h;
  for (size_t i = 0; i + 3 < q.planes.size(); i += 4) {
    h.planes.push_back(Plane{{q.planes[i], q.planes[i + 1], q.planes[i + 2]}, q.planes[i + 3]});
  }
  h.volume = q.volume;
  h.vertex_count = q.vertex_count;
  return h;
}

double max_plane_distance(std::span<const Plane> planes, const Vec3& p) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const Plane& pl : planes) worst = std::max(worst, pl.signed_distance(p));
  return worst;
}

double qhull_halfspace_volume(std::span<const Plane> planes, const Vec3& interior) {
  std::vector<double> flat;
  for (const Plane& pl : planes) flat.insert(flat.end(), {pl.normal.x, pl.normal.y, pl.normal.z, pl.offset});
  const double c[3] = {interior.x, interior.y, interior.z};
  const std::vector<double> xyz = qhull::halfspace_vertices(flat, c);
  if (xyz.empty()) return kNaN;
  return qhull::hull(xyz).volume;
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = squared_norm(ab);
  const double t = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * ab));
}

double segment_segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9), then the
  // four endpoint-segment distances as a guard for (nearly) parallel segments.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  double best = std::min({point_segment_distance(p0, q0, q1), point_segment_distance(p1, q0, q1),
                          point_segment_distance(q0, p0, p1), point_segment_distance(q1, p0, p1)});
  if (a <= 0 || e <= 0) return best;
  const double c = dot(d1, r), b = dot(d1, d2), denom = a * e - b * b;
  if (denom <= 1e-14 * a * e) return best;
  double s = std::clamp((b * f - c * e) / denom, 0.0, 1.0);
  double t = (b * s + f) / e;
  if (t < 0) {
    t = 0, s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return std::min(best, norm((p0 + s * d1) - (q0 + t * d2)));
}

double point_face_distance(const Vec3& p, const ConvexPolytope& poly, int f) {
  const auto v = poly.vertices();
  const auto idx = poly.face(f);
  const Vec3 n = poly.plane(f).normal;
  const double h = dot(n, p - v[idx[0]]);
  const Vec3 q = p - h * n;
  bool inside = true;
  double edge = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < idx.size(); ++k) {
    const Vec3& a = v[idx[k]];
    const Vec3& b = v[idx[(k + 1) % idx.size()]];
    if (dot(cross(b - a, q - a), n) < 0) inside = false;
    edge = std::min(edge, point_segment_distance(p, a, b));
  }
  return inside ? std::min(std::fabs(h), edge) : edge;
}

namespace {
// True when the segment [p, q] meets face f of `poly` (the surfaces cross there).
bool segment_meets_face(const Vec3& p, const Vec3& q, const ConvexPolytope& poly, int f) {
  const auto v = poly.vertices();
  const auto idx = poly.face(f);
  const Vec3 n = poly.plane(f).normal;
  const double hp = dot(n, p - v[idx[0]]), hq = dot(n, q - v[idx[0]]);
  if ((hp > 0 && hq > 0) || (hp < 0 && hq < 0) || hp == hq) return false;
  const Vec3 x = p + (hp / (hp - hq)) * (q - p);
  for (size_t k = 0; k < idx.size(); ++k) {
    const Vec3& s = v[idx[k]];
    const Vec3& t = v[idx[(k + 1) % idx.size()]];
    if (dot(cross(t - s, x - s), n) < 0) return false;
  }
  return true;
}

bool edge_pierces_face(const ConvexPolytope& a, const ConvexPolytope& b) {
  const auto va = a.vertices();
  for (const auto& [i, j] : edges_of(a)) {
    for (int f = 0; f < b.face_count(); ++f) {
      if (segment_meets_face(va[i], va[j], b, f)) return true;
    }
  }
  return false;
}
}  // namespace

double exact_distance(const ConvexPolytope& a, const ConvexPolytope& b) {
  for (const Vec3& v : a.vertices()) {
    if (b.contains(v)) return 0;
  }
  for (const Vec3& v : b.vertices()) {
    if (a.contains(v)) return 0;
  }
  // Overlap without a vertex inside: some edge crosses a face.
  if (edge_pierces_face(a, b) || edge_pierces_face(b, a)) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& v : a.vertices()) {
    for (int f = 0; f < b.face_count(); ++f) best = std::min(best, point_face_distance(v, b, f));
  }
  for (const Vec3& v : b.vertices()) {
    for (int f = 0; f < a.face_count(); ++f) best = std::min(best, point_face_distance(v, a, f));
  }
  const auto ea = edges_of(a), eb = edges_of(b);
  const auto va = a.vertices(), vb = b.vertices();
  for (const auto& [i, j] : ea) {
    for (const auto& [k, l] : eb) best = std::min(best, segment_segment_distance(va[i], va[j], vb[k], vb[l]));
  }
  return best;
}

double sat_penetration_depth(const ConvexPolytope& a, const ConvexPolytope& b) {
  std::vector<Vec3> axes;
  for (const Plane& pl : a.planes()) axes.push_back(pl.normal);
  for (const Plane& pl : b.planes()) axes.push_back(pl.normal);
  const auto va = a.vertices(), vb = b.vertices();
  for (const auto& [i, j] : edges_of(a)) {
    for (const auto& [k, l] : edges_of(b)) {
      const Vec3 c = cross(va[j] - va[i], vb[l] - vb[k]);
      if (norm(c) > 1e-9 * norm(va[j] - va[i]) * norm(vb[l] - vb[k])) axes.push_back(normalized(c));
    }
  }
  double depth = std::numeric_limits<double>::infinity();
  for (const Vec3& u : axes) {
    double amin = std::numeric_limits<double>::infinity(), amax = -amin, bmin = amin, bmax = -amin;
    for (const Vec3& v : va) amin = std::min(amin, dot(v, u)), amax = std::max(amax, dot(v, u));
    for (const Vec3& v : vb) bmin = std::min(bmin, dot(v, u)), bmax = std::max(bmax, dot(v, u));
    depth = std::min(depth, std::max(0.0, std::min(amax - bmin, bmax - amin)));
  }
  return depth;
}

}  // namespace cellwatch::testing
