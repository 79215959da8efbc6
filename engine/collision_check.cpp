#include "engine/collision_check.h"

#include <limits>

namespace cellwatch {

bool CollisionCheck::inside(const ConvexPolytope& p, const ConvexPolytope& c) const {
  if (p.empty()) return true;
  const Aabb box = c.bounds().inflated(config_.known_tolerance);
  if (!box.contains(p.bounds().min) || !box.contains(p.bounds().max)) return false;
  for (const Vec3& v : p.vertices())
    if (!c.contains(v, config_.known_tolerance)) return false;
  return true;
}

int CollisionCheck::explaining_volume(const ConvexPolytope& p) {
  for (int m = 0; m < static_cast<int>(known_.size()); ++m)
    if (inside(p, known_[m].polytope) && (bodies_.empty() || covered_by_bodies(p, 0))) return m;
  return -1;
}

void CollisionCheck::difference(const ConvexPolytope& p, const ConvexPolytope& c, ReusableList<ConvexPolytope>& out) {
  out.clear();
  const auto planes = c.planes();
  for (size_t i = 0; i < planes.size(); ++i) {
    ConvexPolytope& piece = out.push();
    piece = p;
    // Beyond face i by more than the tolerance that counts as inside (clipped with tolerance 0,
    // so a boundary shared with c does not come back) ...
    bool nonempty = clipper_.clip(piece, Plane{-planes[i].normal, -planes[i].offset - config_.known_tolerance}, 0);
    // ... and inside the faces before it, so the pieces do not repeat each other.
    for (size_t j = 0; j < i && nonempty; ++j) nonempty = clipper_.clip(piece, planes[j]);
    if (!nonempty) out.pop();
  }
}

bool CollisionCheck::covered_by_bodies(const ConvexPolytope& p, int depth) {
  if (p.empty()) return true;
  int next = -1;
  for (int b = 0; b < static_cast<int>(bodies_.size()); ++b) {
    if (body_used_[b]) continue;
    if (inside(p, bodies_[b])) return true;
    if (next < 0 && bodies_[b].bounds().intersects(p.bounds())) next = b;
  }
  if (next < 0) return false;
  body_used_[next] = 1;
  ReusableList<ConvexPolytope>& pieces = pieces_[depth];
  difference(p, bodies_[next], pieces);
  bool covered = true;
  for (size_t k = 0; k < pieces.size() && covered; ++k) covered = covered_by_bodies(pieces[k], depth + 1);
  body_used_[next] = 0;
  return covered;
}

void CollisionCheck::uncovered_pieces(const ConvexPolytope& p, int depth, ReusableList<ConvexPolytope>& out) {
  if (p.empty()) return;
  int next = -1;
  for (int b = 0; b < static_cast<int>(bodies_.size()); ++b) {
    if (body_used_[b]) continue;
    if (inside(p, bodies_[b])) return;
    if (next < 0 && bodies_[b].bounds().intersects(p.bounds())) next = b;
  }
  if (next < 0) {
    out.push() = p;
    return;
  }
  body_used_[next] = 1;
  ReusableList<ConvexPolytope>& pieces = pieces_[depth];
  difference(p, bodies_[next], pieces);
  for (size_t k = 0; k < pieces.size(); ++k) uncovered_pieces(pieces[k], depth + 1, out);
  body_used_[next] = 0;
}

bool CollisionCheck::distance_unexplained(const ConvexPolytope& zone, const ConvexPolytope& object, int volume,
                                          DistanceResult& best) {
  best = {DistanceStatus::separated, std::numeric_limits<double>::infinity(), {}, {}};
  rest_.clear();
  // The object outside the explaining volume, less what other volumes explain ...
  ReusableList<ConvexPolytope>& outside = pieces_.back();
  difference(object, known_[volume].polytope, outside);
  for (const ConvexPolytope& piece : outside)
    if (explaining_volume(piece) < 0) rest_.push() = piece;
  // ... and its part inside that volume but away from every body.
  if (!bodies_.empty() && clipper_.intersect(object, known_[volume].polytope, scratch_))
    uncovered_pieces(scratch_, 0, rest_);
  for (const ConvexPolytope& piece : rest_) {
    if (zone.bounds().distance(piece.bounds()) >= best.distance) continue;
    const DistanceResult d = distance(zone, piece);
    if (d.status == DistanceStatus::failed) return false;
    if (d.distance < best.distance) best = d;
    if (best.distance == 0) break;
  }
  return true;
}

const CollisionCheck::Result& CollisionCheck::check(std::span<const ConvexPolytope> zones,
                                                    std::span<const ZoneSource> sources,
                                                    std::span<const FusedObject> objects,
                                                    std::span<const FusedObject> known,
                                                    std::span<const ConvexPolytope> bodies) {
  Result& r = result_;
  r = Result{};
  r.min_distance = std::numeric_limits<double>::infinity();
  known_ = known;
  bodies_ = bodies;
  body_used_.assign(bodies.size(), 0);
  if (pieces_.size() < bodies.size() + 2) pieces_.resize(bodies.size() + 2);
  known_object_.assign(objects.size(), 0);
  for (size_t j = 0; j < objects.size(); ++j) {
    if (explaining_volume(objects[j].polytope) >= 0) {
      known_object_[j] = 1;
      ++r.skipped_known;
    }
  }

  for (int n = 0; n < static_cast<int>(zones.size()); ++n) {
    const ConvexPolytope& zone = zones[n];
    for (int j = 0; j < static_cast<int>(objects.size()); ++j) {
      if (known_object_[j]) continue;
      const ConvexPolytope& object = objects[j].polytope;
      if (zone.bounds().distance(object.bounds()) > r.min_distance) continue;
      DistanceResult d = distance(zone, object);
      if (d.status == DistanceStatus::overlapping) {
        // The paper's test: the overlap is no collision when a known volume explains it.
        const bool overlaps = clipper_.intersect(zone, object, overlap_);
        const int m = overlaps ? explaining_volume(overlap_) : -1;
        if (m < 0) {
          r.collision = true;
          r.collision_config = sources[n].config;
          r.collision_zone = n;
          r.collision_object = j;
          r.min_distance = 0;
          r.closest_zone = n;
          r.closest_object = j;
          r.closest_point_zone = r.closest_point_object = overlaps ? overlap_.centroid() : zone.centroid();
          return r;
        }
        ++r.explained_overlaps;
        if (!distance_unexplained(zone, object, m, d)) d.status = DistanceStatus::failed;
      }
      if (d.status == DistanceStatus::failed) {
        r.ok = false;
        r.failed_zone = n;
        r.failed_object = j;
        r.min_distance = 0;
        return r;
      }
      if (d.distance < r.min_distance) {
        r.min_distance = d.distance;
        r.closest_zone = n;
        r.closest_object = j;
        r.closest_point_zone = d.point_a;
        r.closest_point_object = d.point_b;
      }
    }
  }
  return r;
}

}  // namespace cellwatch
