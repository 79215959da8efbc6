#include "kernels/intersect.h"

#include <algorithm>
#include <cmath>

#include "kernels/column_passes.h"

namespace cellwatch {

namespace {

constexpr signed char kInside = -1, kOn = 0, kOutside = 1, kDead = 2;

bool finite_plane(const Plane& pl) {
  return is_finite(pl.normal) && std::isfinite(pl.offset) && squared_norm(pl.normal) > 0;
}

double sanitized(double tolerance) { return std::isfinite(tolerance) ? std::max(tolerance, 0.0) : 0.0; }

// True when some plane of q has every vertex of p more than `margin` beyond it. Clipping p by
// q's planes in order then ends empty at that plane at the latest: whatever the cuts before it
// keep, every vertex is a vertex of p or a point on one of its edges, so still beyond it (the
// margin covers their round-off), and a cut with no vertex inside returns empty. Saying so
// first skips those cuts and gives the same answer.
bool separated(const ConvexPolytope& p, const ConvexPolytope& q, double margin) {
  const Aabb& box = p.bounds();
  const Vec3 centre = box.center();
  for (const Plane& pl : q.planes()) {
    if (!finite_plane(pl)) continue;  // the clipping skips it too
    const Vec3& n = pl.normal;
    const double reach = box.reach(n);
    const double mid = dot(n, centre) - pl.offset;
    // Written so that a NaN counts as not beyond (the clipping keeps such a vertex).
    if (!(mid + reach > margin)) continue;  // the whole box is not beyond
    if (mid - reach > margin) return true;
    bool beyond = true;
    for (const Vec3& v : p.vertices()) {
      if (!(pl.signed_distance(v) > margin)) {
        beyond = false;
        break;
      }
    }
    if (beyond) return true;
  }
  return false;
}

}  // namespace

void PolytopeClipper::load(const ConvexPolytope& p) {
  const auto v = p.vertices();
  const int n = static_cast<int>(v.size());
  x_.resize(n), y_.resize(n), z_.resize(n);
  for (int i = 0; i < n; ++i) x_[i] = v[i].x, y_[i] = v[i].y, z_[i] = v[i].z;
  side_.assign(n, kInside);
  distance_.resize(n);
  first_cut_.assign(n, -1);
  cap_next_.assign(n, -1);
  // The faces' indices are one array in p: copied at once, each face keeps its offset.
  const auto indices = p.face_indices();
  pool_.assign(indices.begin(), indices.end());
  face_.resize(static_cast<size_t>(p.face_count()));
  for (int f = 0; f < p.face_count(); ++f) {
    const int begin = p.face_begin(f);
    face_[f] = {begin, p.face_begin(f + 1) - begin, p.plane(f), true};
  }
  face_mark_.assign(face_.size(), -1);
  rebuild_incidence();
  bounds_ = p.bounds();
  live_vertices_ = n;
  live_faces_ = p.face_count();
  live_indices_ = static_cast<long>(pool_.size());
}

size_t PolytopeClipper::alive_indices() const {
  size_t total = 0;
  for (const Face& f : face_) total += f.alive ? static_cast<size_t>(f.size) : 0;
  return total;
}

void PolytopeClipper::rebuild_incidence() {
  incident_.assign(x_.size(), -1);
  incidence_.resize(alive_indices());
  int e = 0;
  for (size_t f = 0; f < face_.size(); ++f) {
    if (!face_[f].alive) continue;
    const int* idx = pool_.data() + face_[f].begin;
    for (int k = 0; k < face_[f].size; ++k, ++e) {
      incidence_[e] = {static_cast<int>(f), incident_[idx[k]]};
      incident_[idx[k]] = e;
    }
  }
}

int PolytopeClipper::add_vertex(const Vec3& p) {
  // Its distance is not needed before the next cut's pass (which sizes distance_).
  x_.push_back(p.x), y_.push_back(p.y), z_.push_back(p.z);
  side_.push_back(new_class_);
  first_cut_.push_back(-1);
  cap_next_.push_back(-1);
  incident_.push_back(-1);
  return static_cast<int>(x_.size()) - 1;
}

void PolytopeClipper::store(ConvexPolytope& out) {
  out.clear();
  out.reserve(live_vertices_, live_faces_, static_cast<int>(live_indices_));
  remap_.resize(x_.size());
  for (size_t i = 0; i < x_.size(); ++i) remap_[i] = side_[i] == kDead ? -1 : out.add_vertex(vertex(static_cast<int>(i)));
  for (const Face& f : face_) {
    if (!f.alive) continue;
    polygon_.clear();
    for (int k = 0; k < f.size; ++k) polygon_.push_back(remap_[pool_[f.begin + k]]);
    out.add_face(polygon_, f.plane);
  }
}

void PolytopeClipper::compact() {
  // Renumber live vertices and rewrite live faces contiguously; the per-cut scratch is all -1
  // between cuts, so it only needs resizing.
  remap_.resize(x_.size());
  bounds_ = Aabb{};
  int n = 0;
  for (size_t i = 0; i < x_.size(); ++i) {
    if (side_[i] == kDead) {
      remap_[i] = -1;
      continue;
    }
    remap_[i] = n;
    x_[n] = x_[i], y_[n] = y_[i], z_[n] = z_[i];
    side_[n] = side_[i];
    bounds_.extend(vertex(n));
    ++n;
  }
  x_.resize(n), y_.resize(n), z_.resize(n);
  side_.resize(n);
  distance_.resize(n);
  first_cut_.resize(n);
  cap_next_.resize(n);
  // Rewritten faces sit at the pool's end in any order: copy into the spare pool, then swap.
  spare_pool_.resize(alive_indices());
  int faces = 0, at = 0;
  for (const Face& f : face_) {
    if (!f.alive) continue;
    Face g = f;
    g.begin = at;
    const int* idx = pool_.data() + f.begin;
    for (int k = 0; k < f.size; ++k) spare_pool_[at++] = remap_[idx[k]];
    face_[faces++] = g;
  }
  face_.resize(faces);
  pool_.swap(spare_pool_);
  face_mark_.assign(face_.size(), -1);
  rebuild_incidence();
}

int PolytopeClipper::cut_vertex(int inside, int outside) {
  for (int c = first_cut_[inside]; c >= 0; c = cuts_[c].next) {
    if (cuts_[c].outside == outside) return cuts_[c].vertex;
  }
  // Both faces of an edge get this one vertex, computed once from the inside end.
  const double si = distance_[inside], so = distance_[outside];
  const Vec3 a = vertex(inside), b = vertex(outside);
  const int id = add_vertex(a + (si / (si - so)) * (b - a));
  if (first_cut_[inside] < 0) cut_from_.push_back(inside);
  cuts_.push_back({outside, id, first_cut_[inside]});
  first_cut_[inside] = static_cast<int>(cuts_.size()) - 1;
  return id;
}

// The cap's boundary as directed edges; a vertex with two successors means the cut is pinched
// (input not convex within the tolerance): the cut fails and is retried or skipped.
bool PolytopeClipper::add_cap_edge(int from, int to) {
  if (from == to || cap_next_[from] != -1) return false;
  cap_next_[from] = to;
  cap_start_.push_back(from);
  return true;
}

void PolytopeClipper::end_cut() {
  for (int v : cut_from_) first_cut_[v] = -1;
  for (int v : cap_start_) cap_next_[v] = -1;
  cut_from_.clear();
  cuts_.clear();
  cap_start_.clear();
}

PolytopeClipper::Result PolytopeClipper::cut(const Plane& plane, double tolerance, bool on_class) {
  if (live_vertices_ == 0) return Result::empty;
  const Vec3& normal = plane.normal;
  const double level = plane.offset + tolerance;
  const double band = on_class ? 0.5 * tolerance : 0.0;

  // Bounding box first: most planes of a fusion partner miss the polytope entirely.
  const double reach = bounds_.reach(normal);
  const double centre = dot(normal, bounds_.center()) - level;
  if (centre + reach < -band) return Result::unchanged;
  if (centre - reach > band) return Result::empty;

  // Distances of all vertices in one vectorisable pass (dead ones repeat a live vertex); most
  // planes that reach the box still leave every vertex inside.
  const int n = static_cast<int>(x_.size());
  distance_.resize(x_.size());
  double* d = distance_.data();
  if (!(plane_distances(normal, level, x_.data(), y_.data(), z_.data(), static_cast<size_t>(n), d) > band))
    return Result::unchanged;

  // A vertex's class follows from its distance, once per cut into side_ (so consistently for
  // every face it is in): outside s > band, inside s < -band (s <= 0 without the on class), on in
  // between (a NaN too). Cut vertices are on the plane: on, or inside without the on class.
  int anchor = -1;      // the first inside vertex
  double kept_max = 0;  // how far kept vertices reach beyond the pushed plane (on vertices)
  outside_.clear();
  signed char* side = side_.data();
  for (int i = 0; i < n; ++i) {
    if (side[i] == kDead) continue;
    const double s = d[i];
    signed char c;
    if (s < -band) {
      c = kInside;
    } else if (!on_class) {
      c = s > 0 ? kOutside : kInside;
    } else {
      c = s > band ? kOutside : kOn;
    }
    side[i] = c;
    if (c == kOutside) {
      outside_.push_back(i);
    } else {
      if (anchor < 0 && c == kInside) anchor = i;
      if (c == kOn) kept_max = std::max(kept_max, s);
    }
  }
  new_class_ = on_class ? kOn : kInside;
  if (outside_.empty()) return Result::unchanged;
  // No inside vertex: every vertex is beyond plane.offset + tolerance / 2, so the exact
  // intersection is empty.
  if (anchor < 0) return Result::empty;

  ++cut_count_;
  const size_t pool_mark = pool_.size(), face_mark = face_.size();
  const long indices_before = live_indices_;
  const int faces_before = live_faces_;
  undo_.clear();
  pending_.clear();
  auto fail = [&] {
    // Undo: scratch reset (it may name new vertices), faces as they were, appended vertices,
    // indices and faces dropped.
    end_cut();
    for (const auto& [f, old] : undo_) face_[f] = old;
    x_.resize(n), y_.resize(n), z_.resize(n);
    side_.resize(n);
    distance_.resize(n);
    first_cut_.resize(n);
    cap_next_.resize(n);
    incident_.resize(n);
    pool_.resize(pool_mark);
    face_.resize(face_mark);
    face_mark_.resize(face_mark);
    live_indices_ = indices_before;
    live_faces_ = faces_before;
    return Result::failed;
  };

  // Only faces around outside vertices change.
  for (int out : outside_) {
    for (int e = incident_[out]; e >= 0; e = incidence_[e].next) {
      const int f = incidence_[e].face;
      if (!face_[f].alive || face_mark_[f] == cut_count_) continue;
      face_mark_[f] = cut_count_;
      const Face face = face_[f];
      undo_.push_back({f, face});
      const int m = face.size, begin = face.begin;
      bool has_in = false;
      for (int k = 0; k < m; ++k) has_in |= side_[pool_[begin + k]] == kInside;
      if (!has_in) {
        // Removed face: where it ran along the plane (on-on edges), the cap takes its place.
        for (int k = 0; k < m; ++k) {
          const int a = pool_[begin + k], b = pool_[begin + (k + 1 == m ? 0 : k + 1)];
          if (side_[a] == kOn && side_[b] == kOn && !add_cap_edge(a, b)) return fail();
        }
        face_[f].alive = false;
        --live_faces_;
        live_indices_ -= m;
        continue;
      }
      // Clipped face, walked from an inside vertex so that every run of outside vertices lies
      // between an exit and an entry; the cap gets the reverse of each exit -> entry edge.
      int k0 = 0;
      while (side_[pool_[begin + k0]] != kInside) ++k0;
      polygon_.clear();
      int exit = -1;
      for (int j = 0, k = k0; j < m; ++j) {
        const int a = pool_[begin + k];
        k = k + 1 == m ? 0 : k + 1;
        const int b = pool_[begin + k];
        const signed char sa = side_[a], sb = side_[b];
        if (sa != kOutside) polygon_.push_back(a);
        if (sa != kOutside && sb == kOutside) {
          exit = sa == kInside ? cut_vertex(a, b) : a;
          if (sa == kInside) {
            polygon_.push_back(exit);
            pending_.push_back({exit, f});
          }
        } else if (sa == kOutside && sb != kOutside) {
          const int entry = sb == kInside ? cut_vertex(b, a) : b;
          if (sb == kInside) {
            polygon_.push_back(entry);
            pending_.push_back({entry, f});
          }
          if (!add_cap_edge(entry, exit)) return fail();
        }
      }
      face_[f].begin = static_cast<int>(pool_.size());
      face_[f].size = static_cast<int>(polygon_.size());
      pool_.insert(pool_.end(), polygon_.begin(), polygon_.end());
      live_indices_ += face_[f].size - m;
    }
  }

  // Close every cap cycle with a face on the pushed plane (further out if an on vertex reaches
  // beyond it), so that every kept vertex satisfies it.
  const Plane cap{normal, level + kept_max};
  for (int start : cap_start_) {
    if (cap_next_[start] == -2) continue;  // already in a closed cycle
    const int begin = static_cast<int>(pool_.size());
    const int f = static_cast<int>(face_.size());
    int cur = start;
    do {
      const int next = cap_next_[cur];
      if (next < 0) return fail();  // open chain or a vertex entered twice
      pool_.push_back(cur);
      pending_.push_back({cur, f});
      cap_next_[cur] = -2;
      cur = next;
    } while (cur != start);
    const int size = static_cast<int>(pool_.size()) - begin;
    if (size < 3) return fail();
    face_.push_back({begin, size, cap, true});
    face_mark_.push_back(cut_count_);
    ++live_faces_;
    live_indices_ += size;
  }
  // A closed surface of genus 0 with every vertex used; anything else means the input was not
  // convex within the tolerance.
  const long vertices = live_vertices_ - static_cast<long>(outside_.size()) + static_cast<long>(x_.size() - n);
  if (live_indices_ % 2 != 0 || vertices - live_indices_ / 2 + live_faces_ != 2) return fail();

  // Commit: outside vertices die (repeating the anchor's coordinates for the distance pass), the
  // new incidences are recorded.
  for (int out : outside_) {
    side_[out] = kDead;
    x_[out] = x_[anchor], y_[out] = y_[anchor], z_[out] = z_[anchor];
  }
  for (const auto& [v, f] : pending_) {
    incidence_.push_back({f, incident_[v]});
    incident_[v] = static_cast<int>(incidence_.size()) - 1;
  }
  live_vertices_ = static_cast<int>(vertices);
  end_cut();
  // Garbage (dead vertices, stale indices and incidences) beyond the live size: compact.
  if (x_.size() > 2 * static_cast<size_t>(live_vertices_) + 64 || pool_.size() > 3 * static_cast<size_t>(live_indices_) + 256 ||
      incidence_.size() > 4 * static_cast<size_t>(live_indices_) + 256) {
    compact();
  } else {
    refit_bounds();
  }
  return Result::clipped;
}

void PolytopeClipper::refit_bounds() {
  // Dead vertices repeat a live vertex's coordinates, so the arrays' extremes are the live
  // vertices' (one vectorisable pass, like the distance pass).
  Vec3 lo, hi;
  column_bounds(x_.data(), y_.data(), z_.data(), x_.size(), lo, hi);
  bounds_ = Aabb::from_min_max(lo, hi);
}

PolytopeClipper::Result PolytopeClipper::cut_or_keep(const Plane& plane, double tolerance) {
  if (!finite_plane(plane)) return Result::unchanged;
  Result r = cut(plane, tolerance, true);
  if (r == Result::failed) r = cut(plane, tolerance, false);
  // Failed twice: unchanged is a superset of the result, so still conservative.
  return r == Result::failed ? Result::unchanged : r;
}

bool PolytopeClipper::clip(ConvexPolytope& p, const Plane& plane, double tolerance) {
  if (p.empty()) return false;
  load(p);
  const Result r = cut_or_keep(plane, sanitized(tolerance));
  if (r == Result::empty) {
    p.clear();
    return false;
  }
  if (r == Result::clipped) store(p);
  return true;
}

bool PolytopeClipper::clip(ConvexPolytope& p, const Aabb& box, double tolerance) {
  if (p.empty()) return false;
  if (box.empty()) {
    p.clear();
    return false;
  }
  tolerance = sanitized(tolerance);
  const Plane planes[6] = {{{1, 0, 0}, box.max.x},  {{-1, 0, 0}, -box.min.x}, {{0, 1, 0}, box.max.y},
                           {{0, -1, 0}, -box.min.y}, {{0, 0, 1}, box.max.z},  {{0, 0, -1}, -box.min.z}};
  load(p);
  bool changed = false;
  for (const Plane& pl : planes) {
    const Result r = cut_or_keep(pl, tolerance);
    if (r == Result::empty) {
      p.clear();
      return false;
    }
    changed = changed || r == Result::clipped;
  }
  if (changed) store(p);
  return true;
}

PolytopeClipper::Start PolytopeClipper::start_intersection(const ConvexPolytope& a, const ConvexPolytope& b,
                                                           ConvexPolytope& out, double& tolerance,
                                                           const ConvexPolytope*& other) {
  tolerance = sanitized(tolerance);
  out.clear();
  if (a.empty() || b.empty()) return Start::empty;
  if (!a.bounds().intersects(b.bounds().inflated(tolerance))) return Start::empty;
  const bool clip_a = clips_first(a, b);  // the smaller box is clipped by the other's planes
  const ConvexPolytope& subject = clip_a ? a : b;
  other = clip_a ? &b : &a;
  if (other->contains(subject, tolerance)) {
    out = subject;
    return Start::done;
  }
  if (subject.contains(*other, tolerance)) {
    out = *other;
    return Start::done;
  }
  // Beyond 2 tolerances a cut finds no vertex inside its pushed plane's band; 1e-12 m more
  // covers the round-off of the cut vertices (and a zero tolerance).
  if (separated(subject, *other, 2 * tolerance + 1e-12)) return Start::empty;
  load(subject);
  return Start::clip;
}

bool PolytopeClipper::intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out,
                                double tolerance) {
  return intersect_unless(a, b, out, [](const Aabb&) { return false; }, tolerance) == Outcome::intersected;
}

bool clips_first(const ConvexPolytope& a, const ConvexPolytope& b) {
  // A cut costs in proportion to the subject, and only the planes that pass through it cut: a
  // small subject (a fusion fragment) meets few planes of a large partner (the next sensor's whole
  // shadow hull), each cutting it little, while the large one clipped by the small one's planes is
  // cut by nearly every one. Measured on every non-empty intersection, both ways (eight_sensors'
  // worker and parcel windows, the paper cell): 2.3-2.6x and 1.15x less than choosing by vertices
  // times the other's planes, within 6-18 % of always taking the cheaper way.
  const double volume_a = a.bounds().volume(), volume_b = b.bounds().volume();
  if (volume_a != volume_b) return volume_a < volume_b;
  return a.vertices().size() * b.planes().size() <= b.vertices().size() * a.planes().size();
}

bool intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out, double tolerance) {
  PolytopeClipper clipper;
  return clipper.intersect(a, b, out, tolerance);
}

}  // namespace cellwatch
