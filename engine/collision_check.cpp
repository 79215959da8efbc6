#include "engine/collision_check.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <limits>

namespace cellwatch {
namespace {

// (zone a, object a) comes before (zone b, object b) in lookahead order.
bool before(int zone_a, int object_a, int zone_b, int object_b) {
  return zone_a < zone_b || (zone_a == zone_b && object_a < object_b);
}

}  // namespace

const CollisionCheck::Result& CollisionCheck::check(std::span<const ConvexPolytope> zones,
                                                    std::span<const ZoneSource> sources,
                                                    std::span<const FusedObject> objects, KnownSpace& known,
                                                    WorkBudget* work) {
  Result& r = result_;
  work_ = work;
  r = Result{};
  r.min_distance = std::numeric_limits<double>::infinity();
  known_object_.assign(objects.size(), 0);
  deferred_.clear();
  for (size_t j = 0; j < objects.size(); ++j) {
    if (!objects[j].unexplained && explains(known, objects[j].polytope, &WorkBudget::Fallbacks::tests)) {
      known_object_[j] = 1;
      ++r.skipped_known;
    }
  }

  // Pass 1a, in lookahead order: the pairs whose boxes are within kContactReach, the only ones that
  // can overlap, so the first collision is at the earliest configuration (the search stops there).
  // Pass 1b: the others, nearest box first, until a box lies beyond the best distance. Either way
  // every distance that needs no rest is taken; the best is the same (the smallest, ties to the
  // first pair in lookahead order), only fewer pairs are computed than in lookahead order.
  near_.clear();
  far_.clear();
  for (int n = 0; n < static_cast<int>(zones.size()); ++n) {
    for (int j = 0; j < static_cast<int>(objects.size()); ++j) {
      if (known_object_[j]) continue;
      const double gap = zones[n].bounds().distance(objects[j].polytope.bounds());
      (gap > kContactReach ? far_ : near_).push_back({gap, n, j});
    }
  }
  if (visit_in_order(near_, false, zones, sources, objects, known) != Step::go_on) return r;
  std::sort(far_.begin(), far_.end(), [](const Pair& a, const Pair& b) {
    return a.gap < b.gap || (a.gap == b.gap && before(a.zone, a.object, b.zone, b.object));
  });
  if (visit_in_order(far_, true, zones, sources, objects, known) != Step::go_on) return r;

  // Pass 2, nearest lower bound first: the rests.
  std::sort(deferred_.begin(), deferred_.end(), [](const Deferred& a, const Deferred& b) {
    const double la = a.whole.distance, lb = b.whole.distance;
    return la < lb || (la == lb && before(a.zone, a.object, b.zone, b.object));
  });
  for (const Deferred& p : deferred_) {
    if (p.whole.distance >= r.min_distance) break;
    short_ = false;
    const DistanceResult d = distance_to_rest(zones[p.zone], objects[p.object].polytope, p,
                                              std::min(r.min_distance, config_.horizon), known);
    if (d.status == DistanceStatus::failed) {
      fail(p.zone, p.object);
      return r;
    }
    if (short_) ++work_->fallbacks().pairs;
    offer(d, p.zone, p.object);
  }
  return r;
}

CollisionCheck::Step CollisionCheck::visit_in_order(std::span<const Pair> pairs, bool by_gap,
                                                    std::span<const ConvexPolytope> zones,
                                                    std::span<const ZoneSource> sources,
                                                    std::span<const FusedObject> objects, KnownSpace& known) {
  // Blocks of pairs: their distances in parallel, then visited one by one in order, as if
  // computed there. A block holds only pairs the order reaches unless the best distance drops
  // within it (by_gap), and grows from a few per thread (a stop soon wastes little) to where the
  // threads' start-up is paid for; the distances past a stop are computed for nothing. One
  // thread: one pair at a time.
  const int threads = tbb::this_task_arena::max_concurrency();
  size_t block = threads > 1 ? kFirstPairsPerThread * static_cast<size_t>(threads) : 1;
  const size_t largest = threads > 1 ? kLargestBlock : 1;
  distances_.resize(largest);
  for (size_t i = 0; i < pairs.size(); block = std::min(2 * block, largest)) {
    size_t end = i;
    while (end < pairs.size() && end - i < block && !(by_gap && pairs[end].gap > result_.min_distance)) ++end;
    if (end == i) break;  // the next box lies beyond the best distance, and so do all after it
    if (end - i == 1) {
      distances_[0] = distance(zones[pairs[i].zone], objects[pairs[i].object].polytope);
    } else {
      tbb::parallel_for(i, end, [&](size_t k) {
        distances_[k - i] = distance(zones[pairs[k].zone], objects[pairs[k].object].polytope);
      });
    }
    for (size_t k = i; k < end; ++k) {
      if (by_gap && pairs[k].gap > result_.min_distance) return Step::go_on;
      if (visit(zones, sources, objects, known, pairs[k].zone, pairs[k].object, distances_[k - i]) != Step::go_on)
        return Step::stop;
    }
    i = end;
  }
  return Step::go_on;
}

CollisionCheck::Step CollisionCheck::visit(std::span<const ConvexPolytope> zones, std::span<const ZoneSource> sources,
                                           std::span<const FusedObject> objects, KnownSpace& known, int n, int j,
                                           const DistanceResult& d) {
  Result& r = result_;
  const ConvexPolytope& zone = zones[n];
  const ConvexPolytope& object = objects[j].polytope;
  if (d.status == DistanceStatus::failed) {
    fail(n, j);
    return Step::stop;
  }
  if (d.status == DistanceStatus::overlapping) {
    // The paper's test: the overlap is no collision when the known space explains it (an
    // overlap that cannot be paid for is a collision).
    const bool paid = !work_ || work_->pay(1);
    if (!paid) ++work_->fallbacks().pairs;
    const bool overlaps = paid && clipper_.intersect(zone, object, overlap_);
    if (!paid || !overlaps || !explains(known, overlap_, &WorkBudget::Fallbacks::pairs)) {
      r.collision = true;
      r.collision_config = sources[n].config;
      r.collision_zone = n;
      r.collision_object = j;
      r.min_distance = 0;
      r.closest_zone = n;
      r.closest_object = j;
      r.closest_point_zone = r.closest_point_object = overlaps ? overlap_.centroid() : zone.centroid();
      return Step::stop;
    }
    ++r.explained_overlaps;
    const Vec3 c = overlap_.centroid();  // what counts is the distance to the rest
    deferred_.push_back({DistanceResult{DistanceStatus::separated, 0.0, c, c}, n, j});
  } else if (known.may_explain(object)) {
    // The nearest part may be explained (a tuple of the robot's shadows reaching beyond
    // known_extent elsewhere): what counts is the distance to the unexplained rest, at least d.
    if (d.distance < r.min_distance) deferred_.push_back({d, n, j});
  } else {
    offer(d, n, j, true);
  }
  return Step::go_on;
}

void CollisionCheck::fail(int n, int j) {
  Result& r = result_;
  r.ok = false;
  r.failed_zone = n;
  r.failed_object = j;
  r.min_distance = 0;
}

void CollisionCheck::offer(const DistanceResult& d, int n, int j, bool tie_to_first) {
  Result& r = result_;
  const bool first = before(n, j, r.closest_zone, r.closest_object);
  if (!(d.distance < r.min_distance || (tie_to_first && d.distance == r.min_distance && first))) return;
  r.min_distance = d.distance;
  r.closest_zone = n;
  r.closest_object = j;
  r.closest_point_zone = d.point_a;
  r.closest_point_object = d.point_b;
}

DistanceResult CollisionCheck::distance_to_rest(const ConvexPolytope& zone, const ConvexPolytope& object,
                                                const Deferred& p, double reach, KnownSpace& known) {
  // The searched region grows from just beyond the lower bound: a near rest is found in a small
  // region, where the decomposition is cheap, and each step that finds nothing proves the rest
  // at least that far. A step the budget cannot pay for ends the ladder at what is proven.
  DistanceResult proven = p.whole;
  for (double r = std::max(2 * p.whole.distance, config_.first_reach);; r *= 2) {
    r = std::min(r, reach);
    DistanceResult d;
    if (!rest_within(zone, object, r, known, d)) {
      short_ = true;
      return proven;
    }
    if (d.status == DistanceStatus::failed || d.distance < r || r >= reach) return d;
    proven.distance = r;
  }
}

bool CollisionCheck::rest_within(const ConvexPolytope& zone, const ConvexPolytope& object, double reach,
                                 KnownSpace& known, DistanceResult& d) {
  if (work_ && !work_->pay(1)) return false;
  d = DistanceResult{DistanceStatus::separated, reach, {}, {}};
  // Every point nearer to the zone than `reach` lies in the zone's box grown by reach.
  near_part_ = object;  // copy-assignment reuses the capacity
  if (!clipper_.clip(near_part_, zone.bounds().inflated(reach))) return true;
  rest_.clear();
  if (work_) {  // out of differences, the pieces not decomposed count whole (a superset)
    known.unexplained_within(near_part_, work_->left(), rest_);
    work_->charge(known.last_differences());
    short_ = short_ || known.last_exhausted();
  } else {
    known.unexplained(near_part_, rest_);
  }
  for (const ConvexPolytope& piece : rest_) {
    if (zone.bounds().distance(piece.bounds()) >= d.distance) continue;
    const DistanceResult e = distance(zone, piece);
    if (e.status == DistanceStatus::failed || e.distance < d.distance) d = e;
    if (d.status == DistanceStatus::failed || d.distance == 0) break;
  }
  return true;
}

bool CollisionCheck::explains(KnownSpace& known, const ConvexPolytope& p, int WorkBudget::Fallbacks::*kind) {
  const bool explained = known.explains_paid(p, work_);
  if (work_ && !explained && known.last_exhausted()) ++(work_->fallbacks().*kind);
  return explained;
}

}  // namespace cellwatch
