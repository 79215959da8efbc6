#include "engine/collision_check.h"

#include <algorithm>
#include <limits>

namespace cellwatch {

const CollisionCheck::Result& CollisionCheck::check(std::span<const ConvexPolytope> zones,
                                                    std::span<const ZoneSource> sources,
                                                    std::span<const FusedObject> objects, KnownSpace& known) {
  Result& r = result_;
  r = Result{};
  r.min_distance = std::numeric_limits<double>::infinity();
  known_object_.assign(objects.size(), 0);
  deferred_.clear();
  for (size_t j = 0; j < objects.size(); ++j) {
    if (!objects[j].unexplained && known.explains(objects[j].polytope)) {
      known_object_[j] = 1;
      ++r.skipped_known;
    }
  }
  const auto fail = [&](int n, int j) -> const Result& {
    r.ok = false;
    r.failed_zone = n;
    r.failed_object = j;
    r.min_distance = 0;
    return r;
  };

  // Pass 1, in lookahead order: collisions, and every distance that needs no rest.
  for (int n = 0; n < static_cast<int>(zones.size()); ++n) {
    const ConvexPolytope& zone = zones[n];
    for (int j = 0; j < static_cast<int>(objects.size()); ++j) {
      if (known_object_[j]) continue;
      const ConvexPolytope& object = objects[j].polytope;
      if (zone.bounds().distance(object.bounds()) > r.min_distance) continue;
      const DistanceResult d = distance(zone, object);
      if (d.status == DistanceStatus::failed) return fail(n, j);
      if (d.status == DistanceStatus::overlapping) {
        // The paper's test: the overlap is no collision when the known space explains it.
        const bool overlaps = clipper_.intersect(zone, object, overlap_);
        if (!overlaps || !known.explains(overlap_)) {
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
        deferred_.push_back({0.0, n, j});  // what counts is the distance to the rest
      } else if (d.distance < r.min_distance && known.may_explain(object)) {
        // The nearest part may be explained (a tuple of the robot's shadows reaching beyond
        // known_extent elsewhere): what counts is the distance to the unexplained rest.
        deferred_.push_back({d.distance, n, j});
      } else {
        offer(d, n, j);
      }
    }
  }

  // Pass 2, nearest lower bound first: the rests.
  std::sort(deferred_.begin(), deferred_.end(), [](const Deferred& a, const Deferred& b) {
    return a.lower < b.lower || (a.lower == b.lower && (a.zone < b.zone || (a.zone == b.zone && a.object < b.object)));
  });
  for (const Deferred& p : deferred_) {
    if (p.lower >= r.min_distance) break;
    const DistanceResult d = distance_to_rest(zones[p.zone], objects[p.object].polytope, p.lower,
                                              std::min(r.min_distance, config_.horizon), known);
    if (d.status == DistanceStatus::failed) return fail(p.zone, p.object);
    offer(d, p.zone, p.object);
  }
  return r;
}

void CollisionCheck::offer(const DistanceResult& d, int n, int j) {
  Result& r = result_;
  if (!(d.distance < r.min_distance)) return;
  r.min_distance = d.distance;
  r.closest_zone = n;
  r.closest_object = j;
  r.closest_point_zone = d.point_a;
  r.closest_point_object = d.point_b;
}

DistanceResult CollisionCheck::distance_to_rest(const ConvexPolytope& zone, const ConvexPolytope& object,
                                                double lower, double reach, KnownSpace& known) {
  // The searched region grows from just beyond the lower bound: a near rest is found in a small
  // region, where the decomposition is cheap, and each step that finds nothing proves the rest
  // at least that far.
  for (double r = std::max(2 * lower, config_.first_reach);; r *= 2) {
    r = std::min(r, reach);
    const DistanceResult d = rest_within(zone, object, r, known);
    if (d.status == DistanceStatus::failed || d.distance < r || r >= reach) return d;
  }
}

DistanceResult CollisionCheck::rest_within(const ConvexPolytope& zone, const ConvexPolytope& object, double reach,
                                           KnownSpace& known) {
  DistanceResult d{DistanceStatus::separated, reach, {}, {}};
  // Every point nearer to the zone than `reach` lies in the zone's box grown by reach.
  near_part_ = object;  // copy-assignment reuses the capacity
  if (!clipper_.clip(near_part_, zone.bounds().inflated(reach))) return d;
  rest_.clear();
  known.unexplained(near_part_, rest_);
  for (const ConvexPolytope& piece : rest_) {
    if (zone.bounds().distance(piece.bounds()) >= d.distance) continue;
    const DistanceResult e = distance(zone, piece);
    if (e.status == DistanceStatus::failed || e.distance < d.distance) d = e;
    if (d.status == DistanceStatus::failed || d.distance == 0) break;
  }
  return d;
}

}  // namespace cellwatch
