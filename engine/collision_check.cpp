#include "engine/collision_check.h"

#include <limits>

namespace cellwatch {

int CollisionCheck::containing_known(const ConvexPolytope& p, std::span<const FusedObject> known) const {
  for (int m = 0; m < static_cast<int>(known.size()); ++m) {
    const ConvexPolytope& k = known[m].polytope;
    if (!k.bounds().inflated(config_.known_tolerance).contains(p.bounds().min) ||
        !k.bounds().inflated(config_.known_tolerance).contains(p.bounds().max))
      continue;
    bool inside = true;
    for (const Vec3& v : p.vertices()) {
      if (!k.contains(v, config_.known_tolerance)) {
        inside = false;
        break;
      }
    }
    if (inside) return m;
  }
  return -1;
}

bool CollisionCheck::distance_outside(const ConvexPolytope& zone, const ConvexPolytope& object,
                                      const ConvexPolytope& known, std::span<const FusedObject> all_known,
                                      DistanceResult& best) {
  best = {DistanceStatus::separated, std::numeric_limits<double>::infinity(), {}, {}};
  for (const Plane& f : known.planes()) {
    piece_ = object;
    // Beyond face f by more than the tolerance that counts as inside (clip with tolerance 0 so
    // the shared boundary of object and known volume does not come back).
    const Plane outside{-f.normal, -f.offset - config_.known_tolerance};
    if (!clipper_.clip(piece_, outside, 0)) continue;
    // A piece that another known volume explains is no obstacle either.
    if (containing_known(piece_, all_known) >= 0) continue;
    if (zone.bounds().distance(piece_.bounds()) >= best.distance) continue;
    const DistanceResult d = distance(zone, piece_);
    if (d.status == DistanceStatus::failed) return false;
    if (d.distance < best.distance) best = d;
    if (best.distance == 0) break;
  }
  return true;
}

const CollisionCheck::Result& CollisionCheck::check(std::span<const ConvexPolytope> zones,
                                                    std::span<const ZoneSource> sources,
                                                    std::span<const FusedObject> objects,
                                                    std::span<const FusedObject> known) {
  Result& r = result_;
  r = Result{};
  r.min_distance = std::numeric_limits<double>::infinity();
  known_object_.assign(objects.size(), 0);
  for (size_t j = 0; j < objects.size(); ++j) {
    if (containing_known(objects[j].polytope, known) >= 0) {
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
        // The paper's test: the overlap is explained only if it lies inside one known volume.
        const bool overlaps = clipper_.intersect(zone, object, overlap_);
        const int m = overlaps ? containing_known(overlap_, known) : -1;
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
        if (!distance_outside(zone, object, known[m].polytope, known, d)) d.status = DistanceStatus::failed;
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
