// FCL's libccd-based GJK distance between convex polytopes: a second, independent GJK for the
// distance suites (cellwatch's distance() runs its own GJK with a separating-axis certificate),
// and libccd's GJK intersection test. FCL, libccd and Eigen stay inside fcl_oracle.cpp.
#pragma once

#include "kernels/convex_polytope.h"

namespace cellwatch::testing {

struct FclDistance {
  bool separated = false;  // false: in contact, or FCL did not converge
  double distance = 0;     // |point_b - point_a|
  Vec3 point_a, point_b;
};
FclDistance fcl_gjk_distance(const ConvexPolytope& a, const ConvexPolytope& b);

// libccd's GJK intersection test (ccdGJKIntersect, no certificate): for bench/gjk_bench.cpp,
// which times it against the own GJK (it decided overlap in front of it until December 2026).
bool ccd_gjk_intersect(const ConvexPolytope& a, const ConvexPolytope& b);

}  // namespace cellwatch::testing
