// Linked with libqhullcpp, which replaces qh_fprintf process-wide with a version that exits for
// plain qhull_r contexts: the hull must report failure instead of running qhull (and exiting).
#include <gtest/gtest.h>

#include "kernels/convex_hull.h"

namespace cellwatch {
namespace {

TEST(ConvexHullWithQhullcpp, FailsInsteadOfExiting) {
  ConvexPolytope hull = ConvexPolytope::box(Aabb::from_min_max({0, 0, 0}, {1, 1, 1}));
  std::vector<Vec3> pts(hull.vertices().begin(), hull.vertices().end());
  for (int i = 0; i < 50; ++i) pts.push_back({0.02 * i, 0.5, 1.0});  // coplanar points make qhull talk
  EXPECT_EQ(convex_hull(pts, hull), HullStatus::failed);
  EXPECT_TRUE(hull.empty());
  // Degenerate inputs do not need qhull and still work.
  EXPECT_EQ(convex_hull(std::vector<Vec3>{{1, 2, 3}}, hull), HullStatus::thickened);
}

}  // namespace
}  // namespace cellwatch
