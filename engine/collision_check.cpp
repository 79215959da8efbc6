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
  rest_ready_.assign(objects.size(), 0);
  if (rests_.size() < objects.size()) rests_.resize(objects.size());
  for (size_t j = 0; j < objects.size(); ++j) {
    if (!objects[j].unexplained && known.explains(objects[j].polytope)) {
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
        d = distance_to_rest(zone, j, objects[j].polytope, std::min(r.min_distance, config_.horizon), known);
      } else if (d.status == DistanceStatus::separated && d.distance < r.min_distance && known.may_explain(object)) {
        // The nearest part may be explained (a tuple of the robot's shadows reaching beyond
        // known_extent elsewhere): what counts is the distance to the unexplained rest.
        d = distance_to_rest(zone, j, objects[j].polytope, std::min(r.min_distance, config_.horizon), known);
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

DistanceResult CollisionCheck::distance_to_rest(const ConvexPolytope& zone, int j, const ConvexPolytope& object,
                                                double reach, KnownSpace& known) {
  // The rest is decomposed once per object and cycle, then serves every zone.
  ReusableList<ConvexPolytope>& rest = rests_[j];
  if (!rest_ready_[j]) {
    rest.clear();
    known.unexplained(object, rest);
    rest_ready_[j] = 1;
  }
  DistanceResult d{DistanceStatus::separated, reach, {}, {}};
  for (const ConvexPolytope& piece : rest) {
    if (zone.bounds().distance(piece.bounds()) >= d.distance) continue;
    const DistanceResult e = distance(zone, piece);
    if (e.status == DistanceStatus::failed || e.distance < d.distance) d = e;
    if (d.status == DistanceStatus::failed || d.distance == 0) break;
  }
  return d;
}

}  // namespace cellwatch
