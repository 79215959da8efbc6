#include "engine/collision_check.h"

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <cmath>
#include <random>

#include "tests/support/property.h"

namespace cellwatch {
namespace {

ConvexPolytope box(const Vec3& lo, const Vec3& hi) { return ConvexPolytope::box(Aabb::from_min_max(lo, hi)); }
FusedObject object(const Vec3& lo, const Vec3& hi) {
  FusedObject o;
  o.polytope = box(lo, hi);
  return o;
}

// A known space of one sensor whose virtual hulls are the given boxes (no body bound).
struct Known {
  std::vector<ShadowHull> hulls;
  std::vector<std::span<const ShadowHull>> views;
  KnownSpace space;
  explicit Known(const std::vector<FusedObject>& boxes) {
    for (const FusedObject& b : boxes) {
      ShadowHull h;
      h.polytope = b.polytope;
      h.link = 0;
      hulls.push_back(h);
    }
    views.push_back(hulls);
    space.set(boxes.empty() ? std::span<const std::span<const ShadowHull>>() : views, {});
  }
};

TEST(CollisionCheck, DistanceBetweenSeparatedBoxesIsExact) {
  const std::vector<ConvexPolytope> zones = {box({0, 0, 0}, {1, 1, 1})};
  const std::vector<ZoneSource> refs = {{0, 0}};
  const std::vector<FusedObject> objects = {object({4, 0, 0}, {5, 1, 1}), object({1, 1, 3}, {2, 2, 4})};
  CollisionCheck check;
  Known none({});
  const auto& r = check.check(zones, refs, objects, none.space);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.collision);
  EXPECT_NEAR(r.min_distance, 2.0, 1e-9);
  EXPECT_EQ(r.closest_object, 1);
}

TEST(CollisionCheck, FirstCollidingConfigurationIsReported) {
  // Config 0 clear (distance 1), config 1 and 2 collide.
  const std::vector<ConvexPolytope> zones = {box({0, 0, 0}, {1, 1, 1}), box({1.5, 0, 0}, {2.5, 1, 1}),
                                             box({2.5, 0, 0}, {3.5, 1, 1})};
  const std::vector<ZoneSource> refs = {{0, 4}, {1, 4}, {2, 4}};
  const std::vector<FusedObject> objects = {object({2, 0, 0}, {3, 1, 1})};
  CollisionCheck check;
  Known none({});
  const auto& r = check.check(zones, refs, objects, none.space);
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.collision);
  EXPECT_EQ(r.collision_config, 1);
  EXPECT_EQ(r.collision_zone, 1);
  EXPECT_EQ(r.min_distance, 0);
}

TEST(CollisionCheck, ObjectsInsideKnownVolumesAreTheRobot) {
  const std::vector<ConvexPolytope> zones = {box({0, 0, 0}, {1, 1, 1})};
  const std::vector<ZoneSource> refs = {{0, 0}};
  const std::vector<FusedObject> objects = {object({0.2, 0.2, 0.2}, {0.8, 0.8, 0.8})};
  Known known({object({0.1, 0.1, 0.1}, {0.9, 0.9, 0.9})});
  CollisionCheck check;
  const auto& r = check.check(zones, refs, objects, known.space);
  EXPECT_FALSE(r.collision);
  EXPECT_EQ(r.skipped_known, 1);
  EXPECT_TRUE(std::isinf(r.min_distance));
  // Without the known volume it is a collision.
  Known none({});
  EXPECT_TRUE(check.check(zones, refs, objects, none.space).collision);
}

TEST(CollisionCheck, ExplainedOverlapStillMeasuresTheUnexplainedRest) {
  // The object straddles the known volume; the zone overlaps it only inside the known volume.
  // The rest of the object (x > 2) is 1 m from the zone (x <= 1).
  const std::vector<ConvexPolytope> zones = {box({0, 0, 0}, {1, 1, 1})};
  const std::vector<ZoneSource> refs = {{0, 0}};
  const std::vector<FusedObject> objects = {object({0.5, 0, 0}, {3, 1, 1})};
  Known known({object({0, -1, -1}, {2, 2, 2})});
  CollisionCheck check;
  const auto& r = check.check(zones, refs, objects, known.space);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.collision);
  EXPECT_EQ(r.explained_overlaps, 1);
  EXPECT_NEAR(r.min_distance, 1.0, 1e-5);
  // An overlap partly outside the known volume is a collision.
  Known small({object({0, -1, -1}, {0.8, 2, 2})});
  EXPECT_TRUE(check.check(zones, refs, objects, small.space).collision);
  // Two known volumes that together hold the overlap and the object's rest explain both.
  Known two({object({0, -1, -1}, {1.2, 2, 2}), object({1.1, -1, -1}, {4, 2, 2})});
  const auto& both = check.check(zones, refs, objects, two.space);
  EXPECT_FALSE(both.collision);
  EXPECT_EQ(both.skipped_known, 1);
}

// A random scene: z rotated boxes as zones (two per configuration) and no objects as boxes, with
// corners in [-extent, extent]^3.
struct RandomScene {
  std::vector<ConvexPolytope> zones;
  std::vector<ZoneSource> refs;
  std::vector<FusedObject> objects;
  RandomScene(std::mt19937_64& rng, double extent, int z, int no) {
    std::uniform_real_distribution<double> c(-extent, extent), s(0.1, 1.5);
    for (int n = 0; n < z; ++n) {
      const Vec3 lo{c(rng), c(rng), c(rng)};
      zones.push_back(ConvexPolytope::box(Pose::from_rpy(lo, {c(rng), c(rng), c(rng)}), {s(rng), s(rng), s(rng)}));
      refs.push_back({n / 2, n % 2});
    }
    objects.resize(no);
    for (auto& o : objects) {
      const Vec3 lo{c(rng), c(rng), c(rng)};
      o.polytope = box(lo, lo + Vec3{s(rng), s(rng), s(rng)});
    }
  }
};

// `count` random boxes, each overlapping one of the objects (so objects are partly explained).
std::vector<FusedObject> overlapping_boxes(std::mt19937_64& rng, const std::vector<FusedObject>& objects, int count) {
  std::uniform_real_distribution<double> s(0.1, 1.5), u(0, 1);
  std::vector<FusedObject> boxes(count);
  for (auto& k : boxes) {
    const Aabb& b = objects[static_cast<size_t>(u(rng) * objects.size()) % objects.size()].polytope.bounds();
    const Vec3 size = b.size();
    const Vec3 lo = b.min + Vec3{u(rng) * size.x, u(rng) * size.y, u(rng) * size.z} - Vec3{0.5, 0.5, 0.5} * u(rng);
    k = object(lo, lo + Vec3{s(rng), s(rng), s(rng)});
  }
  return boxes;
}

TEST(CollisionCheck, MatchesBruteForceWithoutKnownVolumes) {
  auto rng = testing::test_rng();
  std::uniform_int_distribution<int> nz(1, 6), no(0, 6);
  std::bernoulli_distribution still(0.3);
  int ties = 0;
  for (int iter = 0; iter < testing::property_cases(500); ++iter) {
    const int z = nz(rng);
    RandomScene scene(rng, 3, z, no(rng));
    // A robot standing still repeats its zones: equal distances, which go to the first pair.
    if (still(rng))
      for (int n = 2; n < z; ++n) scene.zones[n] = scene.zones[n - 2];
    const auto& [zones, refs, objects] = scene;
    CollisionCheck check;
    Known none({});
    const auto& r = check.check(zones, refs, objects, none.space);
    ASSERT_TRUE(r.ok);
    double best = INFINITY;
    int first_collision_config = -1, best_zone = -1, best_object = -1, at_best = 0;
    DistanceResult closest;
    for (int n = 0; n < z; ++n)
      for (int j = 0; j < static_cast<int>(objects.size()); ++j) {
        const DistanceResult d = distance(zones[n], objects[j].polytope);
        if (d.status == DistanceStatus::overlapping && first_collision_config < 0) first_collision_config = refs[n].config;
        if (d.status != DistanceStatus::separated) continue;
        at_best = d.distance == best ? at_best + 1 : (d.distance < best ? 1 : at_best);
        if (d.distance < best) best = d.distance, best_zone = n, best_object = j, closest = d;
      }
    EXPECT_EQ(r.collision, first_collision_config >= 0);
    EXPECT_EQ(r.collision_config, first_collision_config);
    if (r.collision) continue;
    ties += at_best > 1;
    // Exactly the first pair in lookahead order at the smallest distance, with its witnesses.
    EXPECT_EQ(r.min_distance, best) << "case " << iter;
    EXPECT_EQ(r.closest_zone, best_zone) << "case " << iter;
    EXPECT_EQ(r.closest_object, best_object) << "case " << iter;
    if (best_zone >= 0) {
      EXPECT_EQ(r.closest_point_zone, closest.point_a) << "case " << iter;
      EXPECT_EQ(r.closest_point_object, closest.point_b) << "case " << iter;
    }
  }
  EXPECT_GT(ties, testing::property_cases(500) / 50);  // the ties were exercised
}


// Partly explained objects: the check (two passes, rests decomposed only near the zone) against
// brute force over every pair, each object's whole rest decomposed.
TEST(CollisionCheck, MatchesBruteForceWithPartlyExplainedObjects) {
  auto rng = testing::test_rng();
  std::uniform_int_distribution<int> nz(1, 8), no(1, 5), nk(1, 4);
  int deferred_cases = 0;
  for (int iter = 0; iter < testing::property_cases(1000); ++iter) {
    const int z = nz(rng);
    const RandomScene scene(rng, 2, z, no(rng));
    const auto& [zones, refs, objects] = scene;
    Known known(overlapping_boxes(rng, objects, nk(rng)));
    CollisionCheck check;
    const auto r = check.check(zones, refs, objects, known.space);
    ASSERT_TRUE(r.ok);

    const double horizon = CollisionCheck::Config{}.horizon;
    double best = INFINITY;
    int first_collision_config = -1;
    PolytopeClipper clipper;
    ConvexPolytope overlap;
    for (int n = 0; n < z; ++n)
      for (const auto& o : objects) {
        if (known.space.explains(o.polytope)) continue;
        const DistanceResult d = distance(zones[n], o.polytope);
        if (d.status == DistanceStatus::overlapping &&
            (!clipper.intersect(zones[n], o.polytope, overlap) || !known.space.explains(overlap))) {
          if (first_collision_config < 0) first_collision_config = refs[n].config;
          continue;
        }
        if (d.status == DistanceStatus::separated && !known.space.may_explain(o.polytope)) {
          best = std::min(best, d.distance);
          continue;
        }
        ++deferred_cases;
        ReusableList<ConvexPolytope> rest;
        known.space.unexplained(o.polytope, rest);
        double to_rest = horizon;
        for (const ConvexPolytope& piece : rest) to_rest = std::min(to_rest, distance(zones[n], piece).distance);
        best = std::min(best, to_rest);
      }
    EXPECT_EQ(r.collision, first_collision_config >= 0) << "case " << iter;
    EXPECT_EQ(r.collision_config, first_collision_config) << "case " << iter;
    if (r.collision) continue;
    EXPECT_LE(r.min_distance, best + 1e-9) << "case " << iter;  // never above the truth
    if (best < horizon) {
      EXPECT_NEAR(r.min_distance, best, 1e-6) << "case " << iter;
    }
  }
  EXPECT_GT(deferred_cases, testing::property_cases(1000) / 4);  // the rests were exercised
}

// The cycle's work budget (WorkBudget): against the same check with an unbounded budget, any
// budget is kept, and what it cannot pay errs safe — a collision at the same or an earlier
// configuration, or a distance no larger; a budget that covers the unbounded spending changes
// nothing.
TEST(CollisionCheck, ABudgetIsKeptAndErrsSafe) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> nz(1, 8), no(1, 5), nk(1, 4);
  int short_cases = 0, needing = 0;
  for (int iter = 0; iter < testing::property_cases(500); ++iter) {
    const int z = nz(rng);
    const RandomScene scene(rng, 2, z, no(rng));
    const auto& [zones, refs, objects] = scene;
    Known known(overlapping_boxes(rng, objects, nk(rng)));
    CollisionCheck check;
    WorkBudget unbounded(1 << 30);
    const CollisionCheck::Result exact = check.check(zones, refs, objects, known.space, &unbounded);
    ASSERT_TRUE(exact.ok);
    ASSERT_EQ(unbounded.fallbacks().total(), 0);
    const int needed = unbounded.spent();
    const int limit = std::max(1, static_cast<int>(u(rng) * 1.5 * needed));
    WorkBudget work(limit);
    const CollisionCheck::Result& r = check.check(zones, refs, objects, known.space, &work);
    ASSERT_TRUE(r.ok);
    ASSERT_LE(work.spent(), limit) << "case " << iter;
    short_cases += limit < needed;
    needing += needed > 0;
    // The first query that gets less than it took unbounded runs out: a fallback, counted.
    if (limit < needed) {
      EXPECT_GT(work.fallbacks().total(), 0) << "case " << iter;
    }
    if (exact.collision) {
      ASSERT_TRUE(r.collision) << "case " << iter;
      EXPECT_LE(r.collision_config, exact.collision_config) << "case " << iter;
    } else if (!r.collision) {
      EXPECT_LE(r.min_distance, exact.min_distance + 1e-9) << "case " << iter;
    }
    if (limit >= needed) {
      EXPECT_EQ(work.fallbacks().total(), 0) << "case " << iter;
      EXPECT_EQ(r.collision, exact.collision) << "case " << iter;
      if (!exact.collision) {
        EXPECT_EQ(r.min_distance, exact.min_distance) << "case " << iter;
      }
    }
  }
  EXPECT_GT(needing, testing::property_cases(500) / 2);
  EXPECT_GT(short_cases, testing::property_cases(500) / 10);  // the fallbacks were exercised
}

// The distances of pass 1 are computed in parallel blocks (visit_in_order): on any number of
// threads the check must give what one thread gives, one pair at a time - every field of the
// result, the work it spent and its fallbacks (with a budget that runs short in some cases).
TEST(CollisionCheck, TheSameResultOnAnyNumberOfThreads) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> nz(1, 40), no(1, 8), nk(0, 4);
  int collisions = 0, separated = 0;
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    const int z = nz(rng);
    const RandomScene scene(rng, 4, z, no(rng));
    const auto& zones = scene.zones;  // named, not bound: the arena's lambda captures them
    const auto& refs = scene.refs;
    const auto& objects = scene.objects;
    Known known(overlapping_boxes(rng, objects, nk(rng)));
    const int limit = u(rng) < 0.3 ? 1 + static_cast<int>(u(rng) * 20) : 1 << 30;
    std::vector<CollisionCheck::Result> results;
    std::vector<int> spent, fallbacks;
    for (const int threads : {1, 2, 4}) {
      tbb::task_arena arena(threads);
      CollisionCheck check;
      WorkBudget work(limit);
      arena.execute([&] { results.push_back(check.check(zones, refs, objects, known.space, &work)); });
      spent.push_back(work.spent());
      fallbacks.push_back(work.fallbacks().total());
    }
    const CollisionCheck::Result& one = results[0];
    collisions += one.collision;
    separated += !one.collision && one.closest_zone >= 0;
    for (size_t t = 1; t < results.size(); ++t) {
      const CollisionCheck::Result& r = results[t];
      EXPECT_EQ(r.ok, one.ok) << "case " << iter;
      EXPECT_EQ(r.collision, one.collision) << "case " << iter;
      EXPECT_EQ(r.collision_config, one.collision_config) << "case " << iter;
      EXPECT_EQ(r.collision_zone, one.collision_zone) << "case " << iter;
      EXPECT_EQ(r.collision_object, one.collision_object) << "case " << iter;
      EXPECT_EQ(r.min_distance, one.min_distance) << "case " << iter;
      EXPECT_EQ(r.closest_zone, one.closest_zone) << "case " << iter;
      EXPECT_EQ(r.closest_object, one.closest_object) << "case " << iter;
      EXPECT_EQ(r.closest_point_zone, one.closest_point_zone) << "case " << iter;
      EXPECT_EQ(r.closest_point_object, one.closest_point_object) << "case " << iter;
      EXPECT_EQ(r.skipped_known, one.skipped_known) << "case " << iter;
      EXPECT_EQ(r.explained_overlaps, one.explained_overlaps) << "case " << iter;
      EXPECT_EQ(spent[t], spent[0]) << "case " << iter;
      EXPECT_EQ(fallbacks[t], fallbacks[0]) << "case " << iter;
    }
  }
  // Both endings were exercised.
  EXPECT_GT(collisions, testing::property_cases(300) / 10);
  EXPECT_GT(separated, testing::property_cases(300) / 10);
}

}  // namespace
}  // namespace cellwatch
