#include "engine/fragment_groups.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "engine/fusion.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

const ConvexPolytope kGroupSpace = ConvexPolytope::box(Aabb::from_min_max({-10, -10, -10}, {10, 10, 10}));

ShadowHull hull(int sensor, int segment, const Aabb& box, int link) {
  ShadowHull h;
  h.polytope = ConvexPolytope::box(box);
  h.sensor = sensor;
  h.segment = segment;
  h.link = link;
  return h;
}

TEST(FragmentGroups, PiecesDifferingOnlyInKnownFragmentsBecomeOne) {
  // Sensor 0 sees an unknown object (one hull); sensor 1 sees that space inside three known
  // fragments of one body. Fusion gives three pieces; the group is one object holding them all,
  // inside the unknown hull.
  const std::vector<ShadowHull> s0 = {hull(0, 0, Aabb::from_min_max({0, 0, 0}, {3, 1, 1}), -1)};
  const std::vector<ShadowHull> s1 = {hull(1, 0, Aabb::from_min_max({-1, -1, -1}, {0.9, 2, 2}), 2),
                                      hull(1, 1, Aabb::from_min_max({1.1, -1, -1}, {1.9, 2, 2}), 2),
                                      hull(1, 2, Aabb::from_min_max({2.1, -1, -1}, {4, 2, 2}), 2)};
  const std::span<const ShadowHull> hulls[] = {s0, s1};
  Fusion fusion({});
  ReusableList<FusedObject> out;
  fusion.fuse(hulls, kGroupSpace, out);
  ASSERT_EQ(out.size(), 3u);
  std::vector<ConvexPolytope> pieces;
  for (const FusedObject& o : out) pieces.push_back(o.polytope);
  FragmentGroups two({});  // by default a group needs two unknown members: these have one
  EXPECT_EQ(two.merge(hulls, kGroupSpace, out, nullptr), 0);
  ASSERT_EQ(out.size(), 3u);
  FragmentGroups groups({.min_unknown = 1});
  EXPECT_EQ(groups.merge(hulls, kGroupSpace, out, nullptr), 2);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].group);
  EXPECT_EQ(out[0].tuple, (std::vector<int>{0, -1}));
  for (const ConvexPolytope& p : pieces)
    for (const Vec3& v : p.vertices()) EXPECT_TRUE(out[0].polytope.contains(v, 1e-9));
  EXPECT_NEAR(out[0].polytope.volume(), 3.0, 1e-9);  // the box around the pieces, within the unknown hull
  // With the cycle's budget: the group costs a clip per bound (the box, one unknown member); a
  // budget that cannot pay for it leaves the pieces as they are and counts the fallback.
  fusion.fuse(hulls, kGroupSpace, out);
  WorkBudget one(1);
  EXPECT_EQ(groups.merge(hulls, kGroupSpace, out, nullptr, &one), 0);
  EXPECT_EQ(out.size(), 3u);
  EXPECT_EQ(one.spent(), 0);
  EXPECT_EQ(one.fallbacks().groups, 1);
  WorkBudget two_clips(2);
  EXPECT_EQ(groups.merge(hulls, kGroupSpace, out, nullptr, &two_clips), 2);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(two_clips.spent(), 2);
  EXPECT_EQ(two_clips.fallbacks().total(), 0);
  FragmentGroups off({.merge = false});
  fusion.fuse(hulls, kGroupSpace, out);
  EXPECT_EQ(off.merge(hulls, kGroupSpace, out, nullptr), 0);
  EXPECT_EQ(out.size(), 3u);
}

// Random boxes over three sensors, half of them a known body's, with a known space of the known
// ones (grown) and one body.
struct RandomGroupScene {
  std::vector<std::vector<ShadowHull>> per, virt;
  std::vector<std::span<const ShadowHull>> hulls, virtual_hulls;
  std::vector<ConvexPolytope> bodies = {ConvexPolytope::box(Aabb::from_min_max({-1, -1, -1}, {1, 1, 1}))};
  KnownSpace known;  // keeps pointers to the hulls and bodies: the scene is not copied
  RandomGroupScene(const RandomGroupScene&) = delete;
  // per_sensor boxes per sensor with corners in [-extent, extent]^3 (denser: more groups).
  explicit RandomGroupScene(std::mt19937_64& rng, int per_sensor = 6, double extent = 2) : per(3), virt(3) {
    std::uniform_real_distribution<double> c(-extent, extent), s(0.3, 2.5);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < per_sensor; ++k) {
        const Vec3 lo{c(rng), c(rng), c(rng)};
        const Aabb box = Aabb::from_min_max(lo, lo + Vec3{s(rng), s(rng), s(rng)});
        per[i].push_back(hull(i, k, box, k % 2 ? 1 : -1));
        if (k % 2) virt[i].push_back(hull(i, k, box.inflated(0.1), 1));
      }
    hulls.assign(per.begin(), per.end());
    virtual_hulls.assign(virt.begin(), virt.end());
    known.set(virtual_hulls, bodies);
  }
};

TEST(FragmentGroups, EveryPieceStaysCoveredAndExplainedPiecesStayApart) {
  // Random scenes (RandomGroupScene): after the merge every point of every unexplained piece is
  // in an output object, groups lie in their unknown hulls, and explained pieces are unchanged.
  auto rng = testing::test_rng();
  int merged = 0;
  for (int iter = 0; iter < testing::property_cases(200); ++iter) {
    RandomGroupScene scene(rng);
    const auto& per = scene.per;
    const auto& hulls = scene.hulls;
    KnownSpace& known = scene.known;
    Fusion fusion({});
    ReusableList<FusedObject> out;
    fusion.fuse(hulls, kGroupSpace, out);
    std::vector<FusedObject> before(out.begin(), out.end());
    FragmentGroups groups({});
    merged += groups.merge(hulls, kGroupSpace, out, &known);
    ASSERT_LE(out.size(), before.size());
    for (const FusedObject& o : out) {
      if (!o.group) continue;
      for (int i = 0; i < 3; ++i) {
        if (o.tuple[i] < 0) continue;
        ASSERT_EQ(per[i][o.tuple[i]].link, -1);
        for (const Vec3& v : o.polytope.vertices()) EXPECT_LE(per[i][o.tuple[i]].polytope.max_plane_distance(v), 1e-7);
      }
    }
    for (const FusedObject& b : before) {
      const bool explained = known.explains(b.polytope);
      bool found = false;
      for (const FusedObject& o : out) {
        if (explained) {
          found = found || (!o.group && o.tuple == b.tuple);
          continue;
        }
        bool all = true;
        for (const Vec3& v : b.polytope.vertices()) all = all && o.polytope.contains(v, 1e-7);
        found = found || all;
      }
      ASSERT_TRUE(found) << "iteration " << iter << (explained ? ": an explained piece was merged" : ": a piece was lost");
    }
  }
  EXPECT_GT(merged, 0);
}

// The groups' supersets are built in parallel: on any number of threads the merge must give what
// one thread gives - the same objects bit for bit, the same work and fallbacks (with budgets that
// run short in some cases).
TEST(FragmentGroups, TheSameResultOnAnyNumberOfThreads) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  int merged = 0, short_budgets = 0;
  for (int iter = 0; iter < testing::property_cases(200); ++iter) {
    RandomGroupScene scene(rng, 14, 1.5);
    Fusion fusion({});
    ReusableList<FusedObject> fused;
    fusion.fuse(scene.hulls, kGroupSpace, fused);
    const int limit = u(rng) < 0.3 ? 1 + static_cast<int>(u(rng) * 20) : 1 << 30;
    std::vector<std::vector<FusedObject>> outs;
    std::vector<int> merges, spent, fallbacks;
    for (const int threads : {1, 2, 4}) {
      ReusableList<FusedObject> out;
      for (const FusedObject& o : fused) out.push() = o;
      FragmentGroups groups({});
      WorkBudget work(limit);
      tbb::task_arena arena(threads);
      arena.execute([&] { merges.push_back(groups.merge(scene.hulls, kGroupSpace, out, &scene.known, &work)); });
      outs.emplace_back(out.begin(), out.end());
      spent.push_back(work.spent());
      fallbacks.push_back(work.fallbacks().total());
    }
    merged += merges[0];
    short_budgets += fallbacks[0] > 0;
    for (size_t t = 1; t < outs.size(); ++t) {
      ASSERT_EQ(merges[t], merges[0]) << "case " << iter;
      EXPECT_EQ(spent[t], spent[0]) << "case " << iter;
      EXPECT_EQ(fallbacks[t], fallbacks[0]) << "case " << iter;
      ASSERT_EQ(outs[t].size(), outs[0].size()) << "case " << iter;
      for (size_t j = 0; j < outs[0].size(); ++j) {
        const FusedObject &a = outs[0][j], &b = outs[t][j];
        EXPECT_EQ(b.tuple, a.tuple) << "case " << iter;
        EXPECT_EQ(b.group, a.group) << "case " << iter;
        EXPECT_EQ(b.unexplained, a.unexplained) << "case " << iter;
        const auto va = a.polytope.vertices(), vb = b.polytope.vertices();
        ASSERT_EQ(vb.size(), va.size()) << "case " << iter;
        for (size_t k = 0; k < va.size(); ++k) EXPECT_EQ(vb[k], va[k]) << "case " << iter;
      }
    }
  }
  EXPECT_GT(merged, testing::property_cases(200));  // groups were formed, several per scene
  EXPECT_GT(short_budgets, 0);                      // and some were not paid for
}

}  // namespace
}  // namespace cellwatch
