// Distance and overlap between convex polytopes: libccd GJK/MPR for overlap and penetration, FCL's
// libccd-based GJK for separation distance with witness points. A routine that does not converge
// reports `failed`, which callers treat as unsafe (never as far).
#pragma once

#include "kernels/convex_polytope.h"
#include "kernels/vec3.h"

namespace cellwatch {

enum class DistanceStatus {
  separated,    // distance > 0; witnesses are the closest points
  overlapping,  // the polytopes touch or overlap; distance is 0
  failed,       // GJK did not converge or an input was empty or non-finite: unsafe
};

const char* to_string(DistanceStatus status);

struct DistanceResult {
  DistanceStatus status = DistanceStatus::failed;
  double distance = 0;  // metres; 0 unless separated
  Vec3 point_a, point_b;  // closest points on a and b (world frame) when separated
};

// Separation distance. Never larger than the true distance by more than kDistanceTolerance.
inline constexpr double kDistanceTolerance = 1e-9;
DistanceResult distance(const ConvexPolytope& a, const ConvexPolytope& b);

enum class OverlapStatus { disjoint, overlapping, failed };
// GJK intersection test (libccd).
OverlapStatus overlap(const ConvexPolytope& a, const ConvexPolytope& b);

struct Penetration {
  OverlapStatus status = OverlapStatus::failed;
  double depth = 0;  // metres a must move along `direction` to separate
  Vec3 direction;    // unit
  Vec3 position;     // a point in the overlap
};
// MPR penetration (libccd).
Penetration penetration(const ConvexPolytope& a, const ConvexPolytope& b);

}  // namespace cellwatch
