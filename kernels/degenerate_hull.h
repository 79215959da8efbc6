// What both 3-D hull kernels (qhull's in convex_hull.h, the own one in quick_hull.h) do around the
// 3-D algorithm: reject unusable input, recognise (nearly) coincident, collinear and coplanar point
// sets, and give those a conservative full-dimensional hull (HullStatus::thickened).
#pragma once

#include <span>
#include <vector>

#include "kernels/convex_hull.h"
#include "kernels/convex_hull_2d.h"
#include "kernels/convex_polytope.h"
#include "kernels/vec3.h"

namespace cellwatch {

// An orthonormal right-handed frame fitted to the points: e0 along their longest extent from
// points[0], e1 across it, e2 = e0 x e1. `rank` is the number of axes along which the points
// spread by at least the thickness (0: coincident, 1: collinear, 2: coplanar, 3: solid).
struct HullFrame {
  Vec3 origin, e[3];
  int rank = 0;
  double length = 0;     // distance from origin to the farthest point
  double thickness = 0;  // extent along e2 (rank >= 2)
};

// Buffers of the thickened hull, kept by the caller so that repeated calls do not allocate.
struct DegenerateHullScratch {
  std::vector<Point2> plane_points;  // the points in the frame's (e0, e1) plane
  std::vector<Point2> poly;          // their 2-d hull
  std::vector<int> hull;             // its vertices' indices into plane_points
  std::vector<int> face;
};

// Checks the input and builds the hull of everything that needs no 3-D algorithm: empty input,
// invalid coordinates, rank < 3 or fewer than 4 points. Returns true when it decided (`status`
// and `out` are final); else `frame` describes the solid input.
bool decide_without_3d_hull(std::span<const Vec3> points, const HullOptions& options, DegenerateHullScratch& scratch,
                            ConvexPolytope& out, HullStatus& status, HullFrame& frame);

// After the 3-D algorithm failed: the thickened prism across the frame's thinnest extent if the
// input is nearly flat (qhull's precision checks may defeat such input), else `failed`, `out` empty.
HullStatus nearly_flat_or_failed(std::span<const Vec3> points, const HullFrame& frame, const HullOptions& options,
                                 DegenerateHullScratch& scratch, ConvexPolytope& out);

}  // namespace cellwatch
