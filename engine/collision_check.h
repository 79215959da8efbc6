// Step C: safety zones against the fused objects, minus what the known bodies explain (KnownSpace).
//  - an object the known space wholly explains is the robot (or a known object) itself: skipped;
//  - otherwise GJK distance per (zone, object), pairs skipped when their bounding boxes are
//    already farther apart than the best distance found;
//  - at distance zero the intersection volume is computed; it is a collision unless the known
//    space explains it (the paper's test). Such an explained overlap still counts the distance
//    from the zone to the unexplained rest of the object, so nothing hides behind it;
//  - likewise an object that is partly explained (it meets a known body's grown box) counts by
//    its unexplained rest: the robot's own shadows, intersected over sensors, may reach beyond
//    known_extent somewhere and lie right beside a zone elsewhere.
// Two passes. The first checks the pairs that can overlap in lookahead order, so the first
// collision found is at the earliest configuration (the search stops there), then the others
// nearest box first, and takes every exact distance (the result of lookahead order throughout). Pairs whose
// distance is that of an unexplained rest are deferred with the object's own distance, a lower
// bound of the rest's; the second pass resolves them nearest first and stops at the first bound
// beyond the best distance. Pass 1's distances (GJK, most of its time) are computed a block of
// pairs at a time on the caller's TBB arena, the visits kept in order, so the result is the same
// on any number of threads. Decomposing a rest is the expensive step (convex differences against
// every virtual hull), so it is done only for the region a nearer distance could come from: the
// zone's box grown by the best distance so far. A GJK that fails makes the result unsafe.
// Bounded work (with a WorkBudget, the cycle's): each containment test is charged its convex
// differences, an overlap's intersection and each ladder step's clip one unit. What cannot be paid
// errs safe: an object whose test ran out is an obstacle whole (not the robot), an overlap whose
// test cannot be paid is a collision, and a deferred pair whose rest cannot be resolved counts with
// the distance proven so far — at first its whole object's distance, the lower bound.
#pragma once

#include <span>
#include <vector>

#include "engine/fused_object.h"
#include "engine/known_space.h"
#include "engine/work_budget.h"
#include "kernels/distance.h"
#include "kernels/intersect.h"
#include "kernels/reusable_list.h"
#include "robot/safety_zones.h"

namespace cellwatch {

class CollisionCheck {
 public:
  struct Config {
    // Metres: distances to the unexplained rest of an object whose zone overlap is explained are
    // resolved up to this far; farther rests count as this far (an underestimate: safe).
    double horizon = 2.0;
    // Metres: the first region searched for a rest reaches this far beyond the zone (then 2x, 4x
    // ...): the nearest rest is usually near, and a small region decomposes cheaply.
    double first_reach = 0.05;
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

  CollisionCheck() : CollisionCheck(Config{}) {}
  explicit CollisionCheck(const Config& config) : config_(config) {}

  // zones[n] is sources[n]; zones must be ordered by ascending configuration. With `work`, the
  // known space's work is bounded by it (fallbacks counted there).
  const Result& check(std::span<const ConvexPolytope> zones, std::span<const ZoneSource> sources,
                      std::span<const FusedObject> objects, KnownSpace& known, WorkBudget* work = nullptr);
  // Per object of the last check: 1 when it is wholly explained (the robot itself).
  std::span<const unsigned char> inside_known() const { return known_object_; }

 private:
  // A (zone, object) pair whose distance is the distance to the object's unexplained rest.
  struct Deferred {
    DistanceResult whole;  // the distance to the whole object: a lower bound (0 for an overlap)
    int zone, object;
  };
  // Distance from the zone to the part of the object the known space does not explain (at least
  // p.whole's), resolved up to `reach` (farther: `reach`, an underestimate).
  DistanceResult distance_to_rest(const ConvexPolytope& zone, const ConvexPolytope& object, const Deferred& p,
                                  double reach, KnownSpace& known);
  // The same, searching only the zone's box grown by reach (one step of distance_to_rest); false
  // when the budget cannot pay for it (d untouched).
  bool rest_within(const ConvexPolytope& zone, const ConvexPolytope& object, double reach, KnownSpace& known,
                   DistanceResult& d);
  // known.explains(p), charged to work_; ran out: counted as a fallback of `kind`.
  bool explains(KnownSpace& known, const ConvexPolytope& p, int WorkBudget::Fallbacks::*kind);
  // Pairs whose boxes are this close may overlap: an overlap is at most kContactBand (1e-7 m,
  // kernels/distance.cpp) apart, and so are their boxes.
  static constexpr double kContactReach = 1e-6;
  // A pair of pass 1b, with the distance between its boxes (a lower bound of its distance).
  struct Pair {
    double gap;
    int zone, object;
  };
  enum class Step { go_on, stop };
  // Pass 1 for zone n and object j at distance d: a collision or a failure stops the check
  // (result_ says which), an exact distance is offered, a distance that needs the rest is deferred.
  Step visit(std::span<const ConvexPolytope> zones, std::span<const ZoneSource> sources,
             std::span<const FusedObject> objects, KnownSpace& known, int n, int j, const DistanceResult& d);
  // visit() for each pair in order (with by_gap, until a pair's box gap exceeds the best distance).
  // The distances (GJK, the pass's cost) are computed a block at a time on the caller's arena's
  // threads; the visits, which charge the budget and decide the stop, stay in order on this thread,
  // so the result does not depend on the threads.
  Step visit_in_order(std::span<const Pair> pairs, bool by_gap, std::span<const ConvexPolytope> zones,
                      std::span<const ZoneSource> sources, std::span<const FusedObject> objects, KnownSpace& known);
  static constexpr size_t kFirstPairsPerThread = 4, kLargestBlock = 64;
  void fail(int n, int j);
  // Records d for zone n and object j when it is the best so far; with tie_to_first also when it
  // ties with the best and (n, j) comes first in lookahead order (pass 1 in any order gives the
  // result of pass 1 in lookahead order).
  void offer(const DistanceResult& d, int n, int j, bool tie_to_first = false);

  Config config_;
  Result result_;
  WorkBudget* work_ = nullptr;
  bool short_ = false;  // the current pair's rest was not resolved in full (budget)
  PolytopeClipper clipper_;
  ConvexPolytope overlap_, near_part_;
  ReusableList<ConvexPolytope> rest_;  // pieces covering the near part's unexplained rest
  std::vector<Deferred> deferred_;
  std::vector<Pair> near_, far_;  // pass 1a's pairs (lookahead order), pass 1b's (box gap order)
  std::vector<DistanceResult> distances_;  // one block's
  std::vector<unsigned char> known_object_;
};

}  // namespace cellwatch
