// Test oracles for the geometry kernels, independent of the code under test: qhull (through its
// C++ interface) for hull and halfspace-intersection volumes, and exhaustive feature-pair searches
// for distances and penetration depths.
#pragma once

#include <span>
#include <vector>

#include "kernels/convex_polytope.h"

namespace cellwatch::testing {

// qhull's hull of the points: its facet planes (outward, n.x <= d) and volume. Empty planes and
// NaN volume if qhull fails.
struct QhullHull {
  std::vector<Plane> planes;
  double volume = 0;
  int vertex_count = 0;
};
QhullHull qhull_hull(std::span<const Vec3> points);
double max_plane_distance(std::span<const Plane> planes, const Vec3& p);

// Volume of the intersection of the halfspaces n.x <= d by qhull's halfspace intersection ('H')
// around `interior` (which must lie strictly inside). NaN if qhull fails.
double qhull_halfspace_volume(std::span<const Plane> planes, const Vec3& interior);

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b);
double segment_segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);
// Distance from p to the (planar, convex) face f of `poly`.
double point_face_distance(const Vec3& p, const ConvexPolytope& poly, int f);

// Exact distance between convex polytopes: 0 if one holds a vertex of the other or an edge of one
// crosses a face of the other, else the minimum over vertex-face and edge-edge feature pairs
// (which is where the closest points of disjoint polytopes lie).
double exact_distance(const ConvexPolytope& a, const ConvexPolytope& b);

// Minimum translation distance of overlapping polytopes by the separating-axis theorem over face
// normals and edge-edge cross products (0 when some axis separates them).
double sat_penetration_depth(const ConvexPolytope& a, const ConvexPolytope& b);

}  // namespace cellwatch::testing
