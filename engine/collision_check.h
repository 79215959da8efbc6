// Step C: safety zones against the fused objects, minus what the known volumes explain.
//  - an object lying wholly inside one known volume is the robot itself: skipped;
//  - otherwise GJK distance per (zone, object), pairs skipped when their bounding boxes are
//    already farther apart than the best distance found;
//  - at distance zero the intersection volume is computed; it is a collision unless every one of
//    its vertices lies in one known volume (the paper's test). Such an explained overlap still
//    counts the distance from the zone to the part of the object outside that known volume
//    (a union of one convex piece per face of the known volume), so nothing hides behind it.
// Zones are checked in lookahead order, so the first collision found is at the earliest
// configuration; the search stops there. A GJK that fails makes the result unsafe.
#pragma once

#include <span>
#include <vector>

#include "engine/fused_object.h"
#include "kernels/distance.h"
#include "kernels/intersect.h"
#include "robot/safety_zones.h"

namespace cellwatch {

class CollisionCheck {
 public:
  struct Config {
    // Metres by which a vertex may lie outside a known volume and still count as inside. Known
    // volumes and the robot's own fused pieces share faces (same rays, same clip box), so exact
    // containment fails by rounding; this is the only slack that removes space.
    double known_tolerance = 1e-6;
  };

  struct Result {
    bool ok = true;  // false: a distance computation failed (unsafe)
    double min_distance = 0;
    int closest_zone = -1, closest_object = -1;
    Vec3 closest_point_zone, closest_point_object;
    bool collision = false;
    int collision_config = -1, collision_zone = -1, collision_object = -1;
    int skipped_known = 0;    // objects wholly inside a known volume
    int explained_overlaps = 0;  // zone/object overlaps that lay inside a known volume
    int failed_zone = -1, failed_object = -1;
  };

  explicit CollisionCheck(const Config& config) : config_(config) {}

  // zones[n] is sources[n]; zones must be ordered by ascending configuration.
  const Result& check(std::span<const ConvexPolytope> zones, std::span<const ZoneSource> sources,
                      std::span<const FusedObject> objects, std::span<const FusedObject> known);
  // Per object of the last check: 1 when it lies wholly inside a known volume (the robot itself).
  std::span<const unsigned char> inside_known() const { return known_object_; }

 private:
  // Index of a known volume containing every vertex of p (within tolerance), or -1.
  int containing_known(const ConvexPolytope& p, std::span<const FusedObject> known) const;
  // Distance from `zone` to `object` minus `known` (min over the convex pieces object ∩ {beyond
  // face f}, skipping pieces another known volume explains); false when a GJK call fails.
  bool distance_outside(const ConvexPolytope& zone, const ConvexPolytope& object, const ConvexPolytope& known,
                        std::span<const FusedObject> all_known, DistanceResult& best);

  Config config_;
  Result result_;
  PolytopeClipper clipper_;
  ConvexPolytope overlap_, piece_;
  std::vector<unsigned char> known_object_;
};

}  // namespace cellwatch
