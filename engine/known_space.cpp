#include "engine/known_space.h"

#include <algorithm>
#include <limits>

#include "kernels/plane_tests.h"

namespace cellwatch {
namespace {

// c.contains(v, tolerance), asking first the plane that excluded the previous vertex (`hint`,
// updated): neighbouring vertices are usually excluded by the same face. The same answer, since
// v is inside only if no plane excludes it, whatever the order.
bool within_hinted(const ConvexPolytope& c, const Vec3& v, double tolerance, size_t& hint) {
  if (c.empty()) return false;
  const auto planes = c.planes();
  if (hint < planes.size() && planes[hint].signed_distance(v) > tolerance) return false;
  const size_t k = first_plane_beyond(planes, v, tolerance);  // not the hint's plane: it holds v
  if (k == planes.size()) return true;
  hint = k;
  return false;
}

}  // namespace

void KnownSpace::set(std::span<const std::span<const ShadowHull>> virtual_hulls, std::span<const ConvexPolytope> bodies) {
  sensors_.resize(virtual_hulls.size());
  empty_ = virtual_hulls.empty();
  for (size_t i = 0; i < virtual_hulls.size(); ++i) {
    sensors_[i].clear();
    for (const ShadowHull& h : virtual_hulls[i]) sensors_[i].push_back(&h.polytope);
    empty_ = empty_ || sensors_[i].empty();
  }
  bodies_.clear();
  bodies_bounds_ = Aabb{};
  for (const ConvexPolytope& b : bodies) {
    bodies_.push_back(&b);
    bodies_bounds_.extend(b.bounds());
  }
  reserve_scratch();
}

void KnownSpace::share(const KnownSpace& from) {
  config_ = from.config_;
  sensors_ = from.sensors_;  // copy-assignment reuses the capacity
  bodies_ = from.bodies_;
  bodies_bounds_ = from.bodies_bounds_;
  empty_ = from.empty_;
  reserve_scratch();
}

void KnownSpace::reserve_scratch() {
  size_t largest = bodies_.size();
  for (const Members& m : sensors_) largest = std::max(largest, m.size());
  if (pieces_.size() < largest + 1) pieces_.resize(largest + 1);
  used_.reserve(largest);
  near_.reserve(largest);
}

bool KnownSpace::explains(const Vec3& p_W) const {
  if (empty_) return false;
  bool near = bodies_.empty();
  for (const ConvexPolytope* b : bodies_) near = near || b->contains(p_W, config_.tolerance);
  if (!near) return false;
  for (const Members& sensor : sensors_) {
    bool in = false;
    for (const ConvexPolytope* c : sensor) in = in || c->contains(p_W, config_.tolerance);
    if (!in) return false;
  }
  return true;
}

bool KnownSpace::may_explain(const ConvexPolytope& p) const {
  if (empty_ || p.empty()) return false;
  if (bodies_.empty()) return true;
  for (const ConvexPolytope* b : bodies_)
    if (b->bounds().inflated(config_.tolerance).intersects(p.bounds())) return true;
  return false;
}

void KnownSpace::difference(const ConvexPolytope& p, const ConvexPolytope& c, ReusableList<ConvexPolytope>& out) {
  out.clear();
  // rest_ = p inside the faces before i, kept from face to face (one clip per face instead of i):
  // piece i = rest_ beyond face i, so the pieces do not repeat each other.
  rest_ = p;
  for (const Plane& plane : c.planes()) {
    // rest_'s box bounds normal . v from above: a box wholly inside the face leaves rest_ as it is
    // and gives no piece (both tests below fail), without the pass over the vertices.
    const Aabb& box = rest_.bounds();
    if (dot(plane.normal, box.center()) + box.reach(plane.normal) < plane.offset) continue;
    double reach = -std::numeric_limits<double>::infinity();  // max of normal . v over rest_
    for (const Vec3& v : rest_.vertices()) reach = std::max(reach, dot(plane.normal, v));
    // Beyond the face by more than the tolerance that counts as inside (clipped with tolerance 0,
    // so a boundary shared with c does not come back); a rest_ wholly short of that gives nothing.
    const double beyond = plane.offset + config_.tolerance;
    if (reach >= beyond) {
      ConvexPolytope& piece = out.push();
      piece = rest_;
      if (!clipper_.clip(piece, Plane{-plane.normal, -beyond}, 0)) out.pop();
    }
    // A rest_ wholly inside the face is unchanged by it (the clip would keep every vertex).
    if (reach > plane.offset && !clipper_.clip(rest_, plane)) break;
  }
}

int KnownSpace::best_member(const ConvexPolytope& p, const Members& members, bool& inside_one, bool& every_vertex) {
  // The unused member holding most of p's vertices (recursing on it first keeps the pieces few),
  // whether one holds p, and whether every vertex lies in some member (necessary for coverage).
  inside_one = false;
  every_vertex = true;
  int best = -1, best_count = 0;
  const auto vertices = p.vertices();
  vertex_hit_.assign(vertices.size(), 0);
  for (int m = 0; m < static_cast<int>(members.size()); ++m) {
    if (used_[m]) continue;
    const ConvexPolytope& c = *members[m];
    if (!c.bounds().inflated(config_.tolerance).intersects(p.bounds())) continue;
    // (c is not empty: its box meets p's.) Holding p's box, it holds every vertex: one pass.
    if (box_within_planes(c.planes(), p.bounds(), config_.tolerance)) {
      inside_one = true;
      return m;
    }
    int count = 0;
    size_t hint = 0;
    for (size_t v = 0; v < vertices.size(); ++v) {
      if (!within_hinted(c, vertices[v], config_.tolerance, hint)) continue;
      ++count;
      vertex_hit_[v] = 1;
    }
    if (count == static_cast<int>(vertices.size())) {
      inside_one = true;
      return m;
    }
    if (count > best_count || best < 0) {
      best = m;
      best_count = count;
    }
  }
  for (const unsigned char hit : vertex_hit_) every_vertex = every_vertex && hit;
  return best;
}

bool KnownSpace::vertices_covered(const ConvexPolytope& p, const Members& members) {
  // The members whose box meets p's, once per query (not per vertex); each vertex asks first the
  // member that held the vertex before it (neighbouring vertices usually share one). The same
  // answer: whether some member holds a vertex does not depend on the order they are asked in.
  const Aabb box = p.bounds();
  near_.clear();
  for (const ConvexPolytope* c : members)
    if (c->bounds().inflated(config_.tolerance).intersects(box)) near_.push_back(c);
  const auto vertices = p.vertices();
  if (near_.empty()) return vertices.empty();
  // A member that holds p's box holds every vertex: one pass each for the first member and for
  // each member a vertex moves to, instead of one per vertex.
  if (box_within_planes(near_[0]->planes(), box, config_.tolerance)) return true;
  size_t last = 0, hint = 0;
  for (const Vec3& v : vertices) {
    if (within_hinted(*near_[last], v, config_.tolerance, hint)) continue;
    bool in = false;
    for (size_t k = 0; k < near_.size() && !in; ++k) {
      in = k != last && near_[k]->contains(v, config_.tolerance);
      if (in) last = k, hint = 0;
    }
    if (!in) return false;
    if (box_within_planes(near_[last]->planes(), box, config_.tolerance)) return true;
  }
  return true;
}

bool KnownSpace::covered(const ConvexPolytope& p, const Members& members, int depth) {
  if (p.empty()) return true;
  bool inside_one, every_vertex;
  const int next = best_member(p, members, inside_one, every_vertex);
  if (inside_one) return true;
  if (next < 0 || !every_vertex || --budget_ < 0) return false;
  used_[next] = 1;
  ReusableList<ConvexPolytope>& pieces = pieces_[depth];
  difference(p, *members[next], pieces);
  bool all = true;
  for (size_t k = 0; k < pieces.size() && all; ++k) all = covered(pieces[k], members, depth + 1);
  used_[next] = 0;
  return all;
}

void KnownSpace::uncovered(const ConvexPolytope& p, const Members& members, int depth,
                           ReusableList<ConvexPolytope>& out) {
  if (p.empty()) return;
  bool inside_one, every_vertex;
  const int next = best_member(p, members, inside_one, every_vertex);
  if (inside_one) return;
  if (next < 0 || --budget_ < 0) {
    out.push() = p;
    return;
  }
  used_[next] = 1;
  ReusableList<ConvexPolytope>& pieces = pieces_[depth];
  difference(p, *members[next], pieces);
  for (size_t k = 0; k < pieces.size(); ++k) uncovered(pieces[k], members, depth + 1, out);
  used_[next] = 0;
}

bool KnownSpace::explains_within(const ConvexPolytope& p, int max_differences, std::span<const unsigned char> inside) {
  budget_ = limit_ = std::max(0, std::min(max_differences, config_.max_differences));
  if (empty_) return false;
  if (!bodies_.empty()) {
    const Aabb box = bodies_bounds_.inflated(config_.tolerance);
    if (!box.contains(p.bounds().min) || !box.contains(p.bounds().max)) return false;  // not in N
  }
  // Necessary for coverage, and cheap beside a decomposition: every vertex lies in a member of
  // every set. Most unexplained tuples fail here, in one of the later sets, before the earlier
  // sets are decomposed.
  // The set that failed the last query is asked first (tuples of one region fail at the same
  // sensor): a conjunction of the same tests, so the same answer.
  if (!bodies_.empty() && !vertices_covered(p, bodies_)) return false;
  const size_t n = sensors_.size();
  const size_t first = last_failed_ < n ? last_failed_ : 0;
  for (size_t k = 0; k < n; ++k) {
    const size_t i = (first + k) % n;
    if (i < inside.size() && inside[i]) continue;
    if (!vertices_covered(p, sensors_[i])) {
      last_failed_ = i;
      return false;
    }
  }
  if (!bodies_.empty()) {
    used_.assign(bodies_.size(), 0);
    if (!covered(p, bodies_, 0)) return false;
  }
  for (size_t i = 0; i < sensors_.size(); ++i) {
    if (i < inside.size() && inside[i]) continue;
    used_.assign(sensors_[i].size(), 0);
    if (!covered(p, sensors_[i], 0)) return false;
  }
  return true;
}

bool KnownSpace::near_bodies_within(const ConvexPolytope& p, int max_differences) {
  budget_ = limit_ = std::max(0, std::min(max_differences, config_.max_differences));
  if (bodies_.empty()) return true;
  used_.assign(bodies_.size(), 0);
  return covered(p, bodies_, 0);
}

bool KnownSpace::bodies_hold(const Aabb& box) const {
  if (bodies_.empty()) return true;  // N is everything
  if (box.empty()) return false;
  const Vec3 c = box.center();
  for (const ConvexPolytope* b : bodies_) {
    const auto planes = b->planes();  // a body may be posed: its planes, not its bounds
    if (std::all_of(planes.begin(), planes.end(),
                    [&](const Plane& p) { return dot(p.normal, c) + box.reach(p.normal) <= p.offset; }))
      return true;
  }
  return false;
}

void KnownSpace::unexplained_within(const ConvexPolytope& p, int max_differences, ReusableList<ConvexPolytope>& out,
                                    std::span<const unsigned char> inside) {
  budget_ = limit_ = std::max(0, std::min(max_differences, config_.max_differences));
  if (empty_) {
    out.push() = p;
    return;
  }
  if (!bodies_.empty()) {
    used_.assign(bodies_.size(), 0);
    uncovered(p, bodies_, 0, out);
  }
  for (size_t i = 0; i < sensors_.size(); ++i) {
    if (i < inside.size() && inside[i]) continue;
    used_.assign(sensors_[i].size(), 0);
    uncovered(p, sensors_[i], 0, out);
  }
}

}  // namespace cellwatch
