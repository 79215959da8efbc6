// Step C: safety zones against the fused objects, minus what the known volumes explain.
//
// A point is explained when it lies in some known volume (the intersection of a known body's
// shadows over every sensor: the robot itself, or space hidden behind it) and, when bodies are
// given, within one of the bodies' grown boxes (known_extent around a robot link or known object):
// hidden space farther from every known body stays an obstacle. Union containment is decided
// exactly, by decomposing a polytope minus a box into convex pieces.
//  - an object wholly explained is the robot (or a known object) itself: skipped;
//  - otherwise GJK distance per (zone, object), pairs skipped when their bounding boxes are
//    already farther apart than the best distance found;
//  - at distance zero the intersection volume is computed; it is a collision unless it is
//    explained (the paper's test, with one known volume holding every vertex). Such an explained
//    overlap still counts the distance from the zone to the unexplained rest of the object.
// Zones are checked in lookahead order, so the first collision found is at the earliest
// configuration; the search stops there. A GJK that fails makes the result unsafe.
#pragma once

#include <span>
#include <vector>

#include "engine/fused_object.h"
#include "kernels/distance.h"
#include "kernels/intersect.h"
#include "kernels/reusable_list.h"
#include "robot/safety_zones.h"

namespace cellwatch {

class CollisionCheck {
 public:
  struct Config {
    // Metres by which a vertex may lie outside a known volume (or body box) and still count as
    // inside. Known volumes and the robot's own fused pieces share faces (same rays, same clip
    // box), so exact containment fails by rounding; this is the only slack that removes space.
    double known_tolerance = 1e-6;
  };

  struct Result {
    bool ok = true;  // false: a distance computation failed (unsafe)
    double min_distance = 0;
    int closest_zone = -1, closest_object = -1;
    Vec3 closest_point_zone, closest_point_object;
    bool collision = false;
    int collision_config = -1, collision_zone = -1, collision_object = -1;
    int skipped_known = 0;       // objects wholly explained
    int explained_overlaps = 0;  // zone/object overlaps that were explained
    int failed_zone = -1, failed_object = -1;
  };

  explicit CollisionCheck(const Config& config) : config_(config) {}

  // zones[n] is sources[n]; zones must be ordered by ascending configuration. `bodies` are the
  // known bodies' grown boxes; empty: known volumes explain everything in them (the paper).
  const Result& check(std::span<const ConvexPolytope> zones, std::span<const ZoneSource> sources,
                      std::span<const FusedObject> objects, std::span<const FusedObject> known,
                      std::span<const ConvexPolytope> bodies = {});
  // Per object of the last check: 1 when it is wholly explained (the robot itself).
  std::span<const unsigned char> inside_known() const { return known_object_; }

 private:
  bool inside(const ConvexPolytope& p, const ConvexPolytope& container) const;
  // Index of a known volume holding p whose points are all near a body (p explained), or -1.
  int explaining_volume(const ConvexPolytope& p);
  // p ⊆ the union of the bodies not yet used at this depth.
  bool covered_by_bodies(const ConvexPolytope& p, int depth);
  // Appends to `out` convex pieces covering p minus the union of the bodies.
  void uncovered_pieces(const ConvexPolytope& p, int depth, ReusableList<ConvexPolytope>& out);
  // Convex pieces covering p \ c: p ∩ {beyond face i of c} ∩ {inside faces before i}.
  void difference(const ConvexPolytope& p, const ConvexPolytope& c, ReusableList<ConvexPolytope>& out);
  // Distance from the zone to object minus its explained part; false when a GJK call fails.
  bool distance_unexplained(const ConvexPolytope& zone, const ConvexPolytope& object, int volume,
                            DistanceResult& best);

  Config config_;
  Result result_;
  std::span<const FusedObject> known_;
  std::span<const ConvexPolytope> bodies_;
  std::vector<unsigned char> body_used_;
  PolytopeClipper clipper_;
  ConvexPolytope overlap_, scratch_;
  std::vector<ReusableList<ConvexPolytope>> pieces_;  // per recursion depth
  ReusableList<ConvexPolytope> rest_;
  std::vector<unsigned char> known_object_;
};

}  // namespace cellwatch
