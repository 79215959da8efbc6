#include "kernels/intersect.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace cellwatch {

namespace {

constexpr signed char kInside = -1, kOn = 0, kOutside = 1;

bool finite_plane(const Plane& pl) {
  return is_finite(pl.normal) && std::isfinite(pl.offset) && squared_norm(pl.normal) > 0;
}

// True when every vertex of p lies within `tolerance` inside every plane of q. The bounding boxes
// rule most pairs out at once.
bool inside_all(const ConvexPolytope& p, const ConvexPolytope& q, double tolerance) {
  const Aabb box = q.bounds().inflated(tolerance);
  if (!box.contains(p.bounds().min) || !box.contains(p.bounds().max)) return false;
  for (const Vec3& v : p.vertices()) {
    for (const Plane& pl : q.planes()) {
      if (pl.signed_distance(v) > tolerance) return false;
    }
  }
  return true;
}

}  // namespace

int PolytopeClipper::cut_vertex(const ConvexPolytope& p, int inside, int outside) {
  for (int c = first_cut_[inside]; c >= 0; c = cuts_[c].next) {
    if (cuts_[c].outside == outside) return cuts_[c].vertex;
  }
  // Both faces of an edge get this one vertex, computed once from the inside end.
  const double si = distance_[inside], so = distance_[outside];
  const Vec3& a = p.vertices()[inside];
  const Vec3& b = p.vertices()[outside];
  const int id = work_.add_vertex(a + (si / (si - so)) * (b - a));
  cap_next_.push_back(-1);
  cuts_.push_back({outside, id, first_cut_[inside]});
  first_cut_[inside] = static_cast<int>(cuts_.size()) - 1;
  return id;
}

PolytopeClipper::Result PolytopeClipper::clip_once(ConvexPolytope& p, const Plane& plane, double tolerance,
                                                   bool on_class) {
  const auto v = p.vertices();
  const int n = static_cast<int>(v.size());
  if (n == 0) return Result::empty;
  const Vec3& normal = plane.normal;
  const double level = plane.offset + tolerance;
  const double band = on_class ? 0.5 * tolerance : 0.0;

  // Bounding box first: most planes of a fusion partner miss the polytope entirely.
  const Aabb& box = p.bounds();
  const Vec3 half = 0.5 * box.size();
  const double reach = std::fabs(normal.x) * half.x + std::fabs(normal.y) * half.y + std::fabs(normal.z) * half.z;
  const double centre = dot(normal, box.center()) - level;
  if (centre + reach < -band) return Result::unchanged;
  if (centre - reach > band) return Result::empty;

  distance_.resize(n);
  side_.resize(n);
  int inside = 0, outside = 0;
  double kept_max = 0;  // how far kept vertices reach beyond the pushed plane (on vertices)
  for (int i = 0; i < n; ++i) {
    const double s = dot(normal, v[i]) - level;
    distance_[i] = s;
    const signed char c = on_class ? (s < -band ? kInside : (s > band ? kOutside : kOn)) : (s > 0 ? kOutside : kInside);
    side_[i] = c;
    inside += c == kInside;
    outside += c == kOutside;
    if (c != kOutside) kept_max = std::max(kept_max, s);
  }
  if (outside == 0) return Result::unchanged;
  // No inside vertex: every vertex is beyond plane.offset + tolerance / 2, so the exact
  // intersection is empty.
  if (inside == 0) return Result::empty;

  work_.clear();
  remap_.resize(n);
  first_cut_.assign(n, -1);
  cuts_.clear();
  for (int i = 0; i < n; ++i) remap_[i] = side_[i] != kOutside ? work_.add_vertex(v[i]) : -1;
  cap_next_.assign(work_.vertices().size(), -1);
  cap_start_.clear();
  // The cap's boundary, as directed edges u -> w; a vertex with two successors means the cut is
  // pinched (non-convex input within the tolerance): give up and let the caller retry.
  auto add_cap_edge = [&](int u, int w) {
    if (u == w || cap_next_[u] != -1) return false;
    cap_next_[u] = w;
    cap_start_.push_back(u);
    return true;
  };

  long indices = 0;
  for (int f = 0; f < p.face_count(); ++f) {
    const auto idx = p.face(f);
    const int m = static_cast<int>(idx.size());
    bool has_in = false, has_out = false;
    for (int a : idx) {
      has_in |= side_[a] == kInside;
      has_out |= side_[a] == kOutside;
    }
    polygon_.clear();
    if (!has_out) {
      for (int a : idx) polygon_.push_back(remap_[a]);
    } else if (!has_in) {
      // Removed face: where it ran along the plane (on-on edges), the cap takes its place.
      for (int k = 0; k < m; ++k) {
        const int a = idx[k], b = idx[(k + 1) % m];
        if (side_[a] == kOn && side_[b] == kOn && !add_cap_edge(remap_[a], remap_[b])) return Result::failed;
      }
      continue;
    } else {
      // Clipped face, walked from an inside vertex so that every run of outside vertices lies
      // between an exit and an entry; the cap gets the reverse of each exit -> entry edge.
      int k0 = 0;
      while (side_[idx[k0]] != kInside) ++k0;
      int exit = -1;
      for (int j = 0; j < m; ++j) {
        const int a = idx[(k0 + j) % m], b = idx[(k0 + j + 1) % m];
        const signed char sa = side_[a], sb = side_[b];
        if (sa != kOutside) polygon_.push_back(remap_[a]);
        if (sa != kOutside && sb == kOutside) {
          exit = sa == kInside ? cut_vertex(p, a, b) : remap_[a];
          if (sa == kInside) polygon_.push_back(exit);
        } else if (sa == kOutside && sb != kOutside) {
          const int entry = sb == kInside ? cut_vertex(p, b, a) : remap_[b];
          if (sb == kInside) polygon_.push_back(entry);
          if (!add_cap_edge(entry, exit)) return Result::failed;
        }
      }
    }
    work_.add_face(polygon_, p.plane(f));
    indices += static_cast<long>(polygon_.size());
  }

  // Close every cap cycle with a face on the pushed plane (further out if an on vertex reaches
  // beyond it), so that every kept vertex satisfies it.
  const Plane cap{normal, level + kept_max};
  for (int start : cap_start_) {
    if (cap_next_[start] == -2) continue;  // already in a closed cycle
    polygon_.clear();
    int cur = start;
    do {
      const int next = cap_next_[cur];
      if (next < 0) return Result::failed;  // open chain or a vertex entered twice
      polygon_.push_back(cur);
      cap_next_[cur] = -2;
      cur = next;
    } while (cur != start);
    if (polygon_.size() < 3) return Result::failed;
    work_.add_face(polygon_, cap);
    indices += static_cast<long>(polygon_.size());
  }
  // A closed surface of genus 0 with every vertex used; anything else means the input was not
  // convex within the tolerance.
  const long euler = static_cast<long>(work_.vertices().size()) - indices / 2 + work_.face_count();
  if (indices % 2 != 0 || euler != 2) return Result::failed;
  std::swap(p, work_);
  return Result::clipped;
}

bool PolytopeClipper::clip(ConvexPolytope& p, const Plane& plane, double tolerance) {
  if (p.empty()) return false;
  if (!finite_plane(plane)) return true;
  tolerance = std::isfinite(tolerance) ? std::max(tolerance, 0.0) : 0.0;
  Result r = clip_once(p, plane, tolerance, true);
  if (r == Result::failed) r = clip_once(p, plane, tolerance, false);
  if (r == Result::empty) {
    p.clear();
    return false;
  }
  return true;  // clipped, unchanged, or failed twice: p unchanged is a superset of the result
}

bool PolytopeClipper::intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out,
                                double tolerance) {
  out.clear();
  if (a.empty() || b.empty()) return false;
  if (!a.bounds().intersects(b.bounds().inflated(tolerance))) return false;
  // Clip the one whose clipping is cheaper (vertices times the other's planes).
  const bool clip_a = a.vertices().size() * b.planes().size() <= b.vertices().size() * a.planes().size();
  const ConvexPolytope& subject = clip_a ? a : b;
  const ConvexPolytope& other = clip_a ? b : a;
  if (inside_all(subject, other, tolerance)) {
    out = subject;
    return true;
  }
  if (inside_all(other, subject, tolerance)) {
    out = other;
    return true;
  }
  out = subject;
  for (const Plane& pl : other.planes()) {
    if (!clip(out, pl, tolerance)) return false;
  }
  return true;
}

bool intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out, double tolerance) {
  PolytopeClipper clipper;
  return clipper.intersect(a, b, out, tolerance);
}

}  // namespace cellwatch
