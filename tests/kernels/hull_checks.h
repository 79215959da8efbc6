// Properties every convex hull kernel promises (convex_hull.h, quick_hull.h), as gtest checks.
#pragma once

#include <span>

#include "kernels/convex_polytope.h"
#include "tests/kernels/polytope_oracles.h"

namespace cellwatch::testing {

// Faces are counter-clockwise seen from outside: their Newell normal agrees with their plane.
void expect_faces_ccw(const ConvexPolytope& p);
// Every input point satisfies every plane exactly (tolerance 0).
void expect_contains_all(const ConvexPolytope& p, std::span<const Vec3> points);
void expect_vertices_are_inputs(const ConvexPolytope& p, std::span<const Vec3> points);
// `hull` of `points` against qhull as the oracle: a valid polytope with the contract of
// convex_hull (vertices are inputs, every input inside every plane exactly, faces
// counter-clockwise), its volume qhull's within round-off, and its vertices' hull (by qhull) holds
// every input point: the V-representation is as conservative as the H-representation. Returns the
// oracle's hull.
QhullHull expect_is_the_hull(const ConvexPolytope& hull, std::span<const Vec3> points);
// The points' extent and distance from the origin (at least 1 mm): what tolerances scale with.
double scale_of(std::span<const Vec3> points);

}  // namespace cellwatch::testing
