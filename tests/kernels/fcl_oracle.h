// FCL's libccd-based GJK distance between convex polytopes: a second, independent GJK for the
// distance suites (cellwatch's distance() runs its own GJK with a separating-axis certificate).
// FCL and Eigen stay inside fcl_oracle.cpp.
#pragma once

#include "kernels/convex_polytope.h"

namespace cellwatch::testing {

struct FclDistance {
  bool separated = false;  // false: in contact, or FCL did not converge
  double distance = 0;     // |point_b - point_a|
  Vec3 point_a, point_b;
};
FclDistance fcl_gjk_distance(const ConvexPolytope& a, const ConvexPolytope& b);

}  // namespace cellwatch::testing
