#include "engine/fusion.h"

#include <gtest/gtest.h>

#include <map>

#include "kernels/intersect.h"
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
  ASSERT_EQ(fusion.fuse(hulls, kSpace, out), Fusion::Status::ok);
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
  std::uniform_real_distribution<double> c(-2, 2), s(0.2, 2.5);
  std::uniform_int_distribution<int> sensors(1, 4), count(0, 4);
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    const int n = sensors(rng);
    std::vector<std::vector<ShadowHull>> per(n);
    for (int i = 0; i < n; ++i) {
      const int m = count(rng);
      for (int k = 0; k < m; ++k) {
        const Vec3 lo{c(rng), c(rng), c(rng)};
        per[i].push_back(box_hull(i, k, lo, lo + Vec3{s(rng), s(rng), s(rng)}, k % 2 ? 3 : -1));
      }
    }
    std::vector<std::span<const ShadowHull>> hulls(per.begin(), per.end());
    Fusion fusion({});
    ReusableList<FusedObject> out;
    ASSERT_EQ(fusion.fuse(hulls, kSpace, out), Fusion::Status::ok);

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
  ASSERT_EQ(fusion.fuse(hulls, space, out), Fusion::Status::ok);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].polytope.volume(), 3.0, 1e-7);
}

TEST(Fusion, TooManyObjectsIsAnOverflowNotATruncation) {
  std::vector<ShadowHull> s0, s1;
  for (int k = 0; k < 5; ++k) {
    s0.push_back(box_hull(0, k, {k * 1.0, -1, -1}, {k + 0.5, 10, 1}));
    s1.push_back(box_hull(1, k, {-1, k * 1.0, -1}, {10, k + 0.5, 1}));
  }
  const std::span<const ShadowHull> hulls[] = {s0, s1};
  Fusion small({.max_objects = 24});
  ReusableList<FusedObject> out;
  EXPECT_EQ(small.fuse(hulls, kSpace, out), Fusion::Status::overflow);
  Fusion enough({.max_objects = 25});
  EXPECT_EQ(enough.fuse(hulls, kSpace, out), Fusion::Status::ok);
  EXPECT_EQ(out.size(), 25u);
}

}  // namespace
}  // namespace cellwatch
