#include "engine/fusion.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <map>

#include <tbb/task_arena.h>

#include "kernels/intersect.h"
#include "tests/engine/scene_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

ShadowHull box_hull(int sensor, int segment, const Vec3& lo, const Vec3& hi, int link = -1) {
  ShadowHull h;
  h.polytope = ConvexPolytope::box(Aabb::from_min_max(lo, hi));
  h.sensor = sensor;
  h.segment = segment;
  h.link = link;
  return h;
}

const ConvexPolytope kSpace = ConvexPolytope::box(Aabb::from_min_max({-10, -10, -10}, {10, 10, 10}));

// Random boxes per sensor (shared by the oracle tests): every other one a known link's.
std::vector<std::vector<ShadowHull>> random_hulls(std::mt19937_64& rng, int n, int max_per_sensor) {
  std::uniform_real_distribution<double> c(-2, 2), s(0.2, 2.5);
  std::uniform_int_distribution<int> count(0, max_per_sensor);
  std::vector<std::vector<ShadowHull>> per(n);
  for (int i = 0; i < n; ++i) {
    const int m = count(rng);
    for (int k = 0; k < m; ++k) {
      const Vec3 lo{c(rng), c(rng), c(rng)};
      per[i].push_back(box_hull(i, k, lo, lo + Vec3{s(rng), s(rng), s(rng)}, k % 2 ? 3 : -1));
    }
  }
  return per;
}

TEST(Fusion, TwoSensorsTwoObjectsGiveTheFigureTwoPseudoObjects) {
  // Fig. 2 of the paper from above: two objects seen by two sensors, each sensor's shadows are
  // long boxes along its viewing direction: sensor 0 looks along +y, sensor 1 along -x.
  // Objects at (0,0) and (2,2).
  std::vector<ShadowHull> s0 = {box_hull(0, 0, {-0.5, -0.5, 0}, {0.5, 10, 1}),
                                box_hull(0, 1, {1.5, 1.5, 0}, {2.5, 10, 1})};
  std::vector<ShadowHull> s1 = {box_hull(1, 0, {-10, -0.5, 0}, {0.5, 0.5, 1}),
                                box_hull(1, 1, {-10, 1.5, 0}, {2.5, 2.5, 1})};
  const std::span<const ShadowHull> hulls[] = {s0, s1};
  Fusion fusion({});
  ReusableList<FusedObject> out;
  fusion.fuse(hulls, kSpace, out);
  // Real objects (0,0) and (2,2), and the pseudo-object at (0,2) where sensor 0's shadow of the
  // first object meets sensor 1's shadow of the second. At (2,0) the shadows do not meet.
  std::map<std::pair<int, int>, double> volumes;
  for (const FusedObject& o : out) volumes[{o.tuple[0], o.tuple[1]}] = o.polytope.volume();
  ASSERT_EQ(volumes.size(), 3u);
  EXPECT_NEAR(volumes.at({0, 0}), 1.0, 1e-6);
  EXPECT_NEAR(volumes.at({1, 1}), 1.0, 1e-6);
  EXPECT_NEAR(volumes.at({0, 1}), 1.0, 1e-6);  // x in [-0.5,0.5], y in [1.5,2.5]
}

TEST(Fusion, MatchesBruteForceOverAllTuples) {
  auto rng = testing::test_rng();
  std::uniform_int_distribution<int> sensors(1, 4);
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    const int n = sensors(rng);
    const auto per = random_hulls(rng, n, 4);
    std::vector<std::span<const ShadowHull>> hulls(per.begin(), per.end());
    Fusion fusion({});
    ReusableList<FusedObject> out;
    fusion.fuse(hulls, kSpace, out);
    EXPECT_EQ(fusion.stats().covers, 0);  // the default budget is ample here

    // Oracle: every tuple, intersected directly.
    std::map<std::vector<int>, double> expected;
    std::vector<int> t(n, 0);
    bool any = true;
    for (const auto& p : per) any = any && !p.empty();
    while (any) {
      ConvexPolytope acc = kSpace, next;
      bool nonempty = true;
      for (int i = 0; i < n && nonempty; ++i) {
        nonempty = intersect(acc, per[i][t[i]].polytope, next);
        acc = next;
      }
      if (nonempty) expected[t] = acc.volume();
      int i = 0;
      while (i < n && ++t[i] == static_cast<int>(per[i].size())) t[i++] = 0;
      if (i == n) break;
    }
    ASSERT_EQ(out.size(), expected.size()) << "iteration " << iter;
    for (const FusedObject& o : out) {
      ASSERT_TRUE(expected.count(o.tuple)) << "unexpected tuple";
      EXPECT_NEAR(o.polytope.volume(), expected.at(o.tuple), 1e-7);
      EXPECT_EQ(o.polytope.validate(1e-7), "");
      bool all_known = true;
      for (int i = 0; i < n; ++i) all_known = all_known && per[i][o.tuple[i]].link >= 0;
      EXPECT_EQ(o.all_known, all_known);
    }
  }
}

TEST(Fusion, ResultsAreClippedToTheSurveilledSpace) {
  std::vector<ShadowHull> s0 = {box_hull(0, 0, {0, 0, 0}, {4, 4, 4})};
  const std::span<const ShadowHull> hulls[] = {s0};
  const ConvexPolytope space = ConvexPolytope::box(Aabb::from_min_max({1, 1, 1}, {2, 2, 9}));
  Fusion fusion({});
  ReusableList<FusedObject> out;
  fusion.fuse(hulls, space, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].polytope.volume(), 3.0, 1e-7);
}

TEST(Fusion, AnyBudgetIsKeptAndTheResultCoversTheExactFusion) {
  // Oracle: the unbounded fusion. With any budget, at most max_clips clips are spent, at most
  // max_clips + 1 objects come out, and every point of every exact fused object lies in one of them.
  auto rng = testing::test_rng();
  std::uniform_int_distribution<int> sensors(2, 6), budget(1, 20);
  int covered_cases = 0;
  for (int iter = 0; iter < testing::property_cases(400); ++iter) {
    const int n = sensors(rng);
    const auto per = random_hulls(rng, n, 10);
    std::vector<std::span<const ShadowHull>> hulls(per.begin(), per.end());
    Fusion exact({.max_clips = 1 << 30});
    ReusableList<FusedObject> all, bounded;
    exact.fuse(hulls, kSpace, all);
    EXPECT_EQ(exact.stats().covers, 0);
    const int b = budget(rng);
    Fusion fusion({.max_clips = b});
    fusion.fuse(hulls, kSpace, bounded);
    ASSERT_LE(fusion.stats().clips, b);
    ASSERT_LE(static_cast<int>(bounded.size()), b + 1);
    int covers = 0;
    for (const FusedObject& o : bounded) {
      covers += o.cover;
      EXPECT_EQ(o.polytope.validate(1e-7), "");
      ASSERT_EQ(o.tuple.size(), static_cast<size_t>(n));
      // A cover lies in the hulls it names (the partial tuple it stands for).
      if (!o.cover) continue;
      EXPECT_FALSE(o.all_known);
      for (int i = 0; i < n; ++i) {
        if (o.tuple[i] < 0) continue;
        for (const Vec3& v : o.polytope.vertices())
          EXPECT_LE(per[i][o.tuple[i]].polytope.max_plane_distance(v), 1e-7);
      }
    }
    EXPECT_EQ(covers, fusion.stats().covers);
    covered_cases += covers > 0;
    for (const FusedObject& e : all) {
      for (int k = 0; k < 20; ++k) {
        const Vec3 p = testing::random_point_in(rng, e.polytope);
        bool inside = false;
        for (const FusedObject& o : bounded) inside = inside || o.polytope.contains(p, 1e-7);
        ASSERT_TRUE(inside) << "iteration " << iter << ": budget " << b << " lost a point of tuple " << e.tuple[0];
      }
    }
  }
  EXPECT_GT(covered_cases, testing::property_cases(400) / 20);  // the fallback was exercised
}

TEST(Fusion, EnoughBudgetIsExact) {
  // A budget of exactly what the unbounded search spends gives the same objects and no cover.
  auto rng = testing::test_rng();
  for (int iter = 0; iter < testing::property_cases(100); ++iter) {
    const auto per = random_hulls(rng, 4, 5);
    std::vector<std::span<const ShadowHull>> hulls(per.begin(), per.end());
    Fusion exact({.max_clips = 1 << 30});
    ReusableList<FusedObject> all, bounded;
    exact.fuse(hulls, kSpace, all);
    if (exact.stats().clips == 0) continue;
    Fusion fusion({.max_clips = exact.stats().clips});
    fusion.fuse(hulls, kSpace, bounded);
    EXPECT_EQ(fusion.stats().covers, 0);
    ASSERT_EQ(bounded.size(), all.size());
    for (size_t k = 0; k < all.size(); ++k) EXPECT_EQ(bounded[k].tuple, all[k].tuple);
  }
}

TEST(Fusion, DroppingExplainedSubtreesLosesNoUnexplainedPoint) {
  // Oracle: fusion without known space. Every point of an exact fused object that the known space
  // does not explain lies in an object of the fusion with known space (which drops explained
  // all-known continuations and explained mixed partial tuples with their subtrees).
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> c(-2, 2), big(1.5, 4), small(0.2, 1), shrink(0, 0.3);
  int dropped = 0;
  // The mixed-subtree rule fires in a few per cent of the cases: at least 200 in every build.
  const int cases = std::max(200, testing::property_cases(200));
  for (int iter = 0; iter < cases; ++iter) {
    const int n = 4;
    std::vector<std::vector<ShadowHull>> real(n), virt(n);
    std::vector<ConvexPolytope> bodies;
    for (int b = 0; b < 2; ++b) {
      const Vec3 lo{c(rng), c(rng), c(rng)};
      bodies.push_back(ConvexPolytope::box(Aabb::from_min_max(lo, lo + Vec3{big(rng), big(rng), big(rng)})));
    }
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        const Vec3 lo{c(rng), c(rng), c(rng)}, hi = lo + Vec3{big(rng), big(rng), big(rng)};
        virt[i].push_back(box_hull(i, k, lo, hi, 3));
        // A real known hull lies inside its virtual one (as the sensor stage guarantees).
        const Vec3 d = shrink(rng) * (hi - lo);
        real[i].push_back(box_hull(i, 2 * k, lo + d, hi - d, 3));
        const Vec3 ulo{c(rng), c(rng), c(rng)};
        real[i].push_back(box_hull(i, 2 * k + 1, ulo, ulo + Vec3{small(rng), small(rng), small(rng)}));
      }
    }
    std::vector<std::span<const ShadowHull>> hulls(real.begin(), real.end()), virtual_hulls(virt.begin(), virt.end());
    KnownSpace known;
    known.set(virtual_hulls, bodies);
    Fusion plain({}), pruning({});
    ReusableList<FusedObject> all, kept;
    plain.fuse(hulls, kSpace, all);
    pruning.fuse(hulls, kSpace, kept, &known);
    dropped += pruning.stats().explained;
    for (const FusedObject& e : all) {
      if (known.explains(e.polytope)) continue;  // skipped as the robot itself either way
      bool found = false;
      for (const FusedObject& o : kept) found = found || o.tuple == e.tuple;
      EXPECT_TRUE(found) << "iteration " << iter << ": an unexplained tuple was dropped";
    }
  }
  EXPECT_GT(dropped, 0);  // the mixed-subtree rule was exercised
}

TEST(Fusion, AnObjectBehindTheBodiesForAllButOneSensorStaysAnObstacle) {
  // Four sensors. The first three see only a known body around the region R (their known hulls
  // and virtual hulls hold it); the fourth sees a real object there, and its virtual hulls do not
  // hold R. The all-known partial tuples over the first sensors lie near the bodies, but their
  // completion through the fourth sensor's real hull is not explained: it must be emitted.
  const Vec3 lo{0, 0, 0}, hi{1, 1, 1};
  std::vector<std::vector<ShadowHull>> real(4), virt(4);
  for (int i = 0; i < 3; ++i) {
    real[i].push_back(box_hull(i, 0, lo, hi, 3));
    virt[i].push_back(box_hull(i, 0, lo - Vec3{0.1, 0.1, 0.1}, hi + Vec3{0.1, 0.1, 0.1}, 3));
  }
  real[3].push_back(box_hull(3, 0, {0.2, 0.2, 0.2}, {0.8, 0.8, 0.8}));
  real[3].push_back(box_hull(3, 1, {0.5, -2, -2}, {3, 3, 3}, 3));  // a known hull of its own beside R
  virt[3].push_back(box_hull(3, 1, {0.5, -2, -2}, {3, 3, 3}, 3));
  const std::vector<ConvexPolytope> bodies = {ConvexPolytope::box(Aabb::from_min_max({-1, -1, -1}, {2, 2, 2}))};
  std::vector<std::span<const ShadowHull>> hulls(real.begin(), real.end()), virtual_hulls(virt.begin(), virt.end());
  KnownSpace known;
  known.set(virtual_hulls, bodies);
  Fusion fusion({});
  ReusableList<FusedObject> out;
  fusion.fuse(hulls, kSpace, out, &known);
  // The real hull's part outside the fourth sensor's known hull, x in [0.2, 0.5], is unexplained.
  const Vec3 probe{0.3, 0.5, 0.5};
  ASSERT_FALSE(known.explains(probe));
  bool covered = false;
  for (const FusedObject& o : out) covered = covered || o.polytope.contains(probe, 1e-9);
  EXPECT_TRUE(covered) << "the object the fourth sensor sees was dropped as the robot";
}

TEST(Fusion, ManyFragmentsStayWithinTheBudget) {
  // Two sensors with a grid of thin crossing slabs each: 40 x 40 = 1600 tuples, all non-empty.
  std::vector<ShadowHull> s0, s1, s2;
  for (int k = 0; k < 40; ++k) {
    s0.push_back(box_hull(0, k, {k * 0.1, -1, -1}, {k * 0.1 + 0.05, 10, 1}));
    s1.push_back(box_hull(1, k, {-1, k * 0.1, -1}, {10, k * 0.1 + 0.05, 1}));
  }
  s2.push_back(box_hull(2, 0, {-1, -1, -1}, {10, 10, 0.5}));
  const std::span<const ShadowHull> hulls[] = {s0, s1, s2};
  Fusion exact({.max_clips = 1 << 30});
  ReusableList<FusedObject> out;
  exact.fuse(hulls, kSpace, out);
  EXPECT_EQ(out.size(), 1600u);
  Fusion bounded({.max_clips = 200});
  bounded.fuse(hulls, kSpace, out);
  EXPECT_LE(bounded.stats().clips, 200);
  EXPECT_GT(bounded.stats().covers, 0);
  EXPECT_LE(static_cast<int>(out.size()), 201);
  // Every exact object's centre is covered, and covers were clipped to the last sensor's box.
  for (int a = 0; a < 40; ++a)
    for (int b = 0; b < 40; ++b) {
      const Vec3 p{a * 0.1 + 0.025, b * 0.1 + 0.025, 0};
      bool inside = false;
      for (const FusedObject& o : out) inside = inside || o.polytope.contains(p, 1e-9);
      ASSERT_TRUE(inside) << a << ", " << b;
    }
  for (const FusedObject& o : out) EXPECT_LE(o.polytope.bounds().max.z, 0.5 + 1e-6);
}

TEST(Fusion, TheResultDoesNotDependOnTheThreads) {
  // The search runs in parallel parts. On one thread and on two, with the known space and
  // without, with an ample budget and with ones that make the parts overrun or leave the serial
  // search to cover: the same objects (tuples, flags, vertices bit for bit) in the same order and
  // the same statistics.
  auto rng = testing::test_rng();
  std::uniform_int_distribution<int> sensors(2, 5);
  std::uniform_real_distribution<double> c(-2, 2), big(1.5, 4);
  tbb::task_arena one(1), two(2);
  int overruns = 0, parted = 0, serial = 0;
  const int cases = testing::property_cases(200);
  for (int iter = 0; iter < cases; ++iter) {
    const int n = sensors(rng);
    const auto per = random_hulls(rng, n, 8);
    std::vector<std::span<const ShadowHull>> hulls(per.begin(), per.end());
    std::vector<std::vector<ShadowHull>> virt(n);
    for (int i = 0; i < n; ++i)
      for (const ShadowHull& h : per[i])
        if (h.link >= 0) virt[i].push_back(h);
    const std::vector<ConvexPolytope> bodies{ConvexPolytope::box(Aabb::from_min_max({c(rng), c(rng), c(rng)}, {3, 3, 3}))};
    std::vector<std::span<const ShadowHull>> virtual_hulls(virt.begin(), virt.end());
    KnownSpace known;
    known.set(virtual_hulls, bodies);
    KnownSpace* with = iter % 2 ? &known : nullptr;
    Fusion exact({.max_clips = 1 << 30});
    ReusableList<FusedObject> all;
    exact.fuse(hulls, kSpace, all, with);
    const int need = exact.stats().clips;
    for (const int budget : {1 << 30, std::max(1, need - 1), std::max(1, need / 2), std::max(1, need / 8)}) {
      Fusion a({.max_clips = budget}), b({.max_clips = budget});
      ReusableList<FusedObject> oa, ob;
      one.execute([&] { a.fuse(hulls, kSpace, oa, with); });
      two.execute([&] { b.fuse(hulls, kSpace, ob, with); });
      const Fusion::Stats &sa = a.stats(), &sb = b.stats();
      ASSERT_EQ(sa.clips, sb.clips) << "iteration " << iter << ", budget " << budget;
      EXPECT_LE(sa.clips, budget);
      EXPECT_EQ(sa.covers, sb.covers);
      EXPECT_EQ(sa.explained, sb.explained);
      EXPECT_EQ(sa.pruned, sb.pruned);
      EXPECT_EQ(sa.parts, sb.parts);
      EXPECT_EQ(sa.overrun, sb.overrun);
      EXPECT_EQ(sa.tried, sb.tried);
      EXPECT_EQ(sa.survived, sb.survived);
      ASSERT_EQ(oa.size(), ob.size()) << "iteration " << iter << ", budget " << budget;
      for (size_t k = 0; k < oa.size(); ++k) {
        EXPECT_EQ(oa[k].tuple, ob[k].tuple);
        EXPECT_EQ(oa[k].cover, ob[k].cover);
        EXPECT_EQ(oa[k].unexplained, ob[k].unexplained);
        ASSERT_EQ(oa[k].polytope.vertices().size(), ob[k].polytope.vertices().size());
        for (size_t v = 0; v < oa[k].polytope.vertices().size(); ++v) {
          EXPECT_EQ(oa[k].polytope.vertices()[v].x, ob[k].polytope.vertices()[v].x);
          EXPECT_EQ(oa[k].polytope.vertices()[v].y, ob[k].polytope.vertices()[v].y);
          EXPECT_EQ(oa[k].polytope.vertices()[v].z, ob[k].polytope.vertices()[v].z);
        }
      }
      if (budget == 1 << 30) {  // ample: the whole search, the unbounded one's objects
        ASSERT_EQ(oa.size(), all.size());
        for (size_t k = 0; k < all.size(); ++k) EXPECT_EQ(oa[k].tuple, all[k].tuple);
      }
      overruns += sa.overrun;
      parted += sa.parts > 0 && !sa.overrun;
      serial += sa.parts == 0;
    }
  }
  EXPECT_GT(overruns, 0);  // every path was taken
  EXPECT_GT(parted, cases / 4);
  EXPECT_GT(serial, 0);
}

}  // namespace
}  // namespace cellwatch
