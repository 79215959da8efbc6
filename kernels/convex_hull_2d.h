// The convex hull of points in the plane (Andrew's monotone chain), the one 2-D hull of the code:
// the degenerate 3-D hulls' prisms, the shadow hull builder's footprint cone, the pictures.
//
// The chain needs its input sorted lexicographically; it then runs in linear time. Sorted by
// (x, y) or by (y, x) both give the hull counter-clockwise (y up): swapping the sort keys is a
// reflection of the sweep and the turn test, which cancel. Callers whose points are already in
// such an order (the builder's footprint outline, row by row) skip the sort.
#pragma once

#include <span>
#include <vector>

namespace cellwatch {

struct Point2 {
  double x = 0, y = 0;
};

// Indices into `sorted` of the hull's vertices, counter-clockwise, collinear and repeated points
// dropped. Fewer than 3 points: all of them, in order (no polygon). No allocation once `hull` has
// the capacity of 2 * sorted.size() indices.
void convex_hull_2d_sorted(std::span<const Point2> sorted, std::vector<int>& hull);

// The same for points in any order: sorts `points` by (x, y) in place first.
void convex_hull_2d(std::vector<Point2>& points, std::vector<int>& hull);

}  // namespace cellwatch
