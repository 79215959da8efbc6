// Distance and overlap between convex polytopes: one own GJK (Gilbert's termination test) with a
// separating-axis certificate for the overlap decision and the separation distance with witness
// points; libccd's MPR for the penetration depth. A routine that does not converge reports
// `failed`, which callers treat as unsafe (never as far).
//
// What is guaranteed. All three functions share one overlap decision, so they always agree:
// "separated"/"disjoint" is reported only with a certificate, a separating axis u along which the
// gap min_b(b.u) - max_a(a.u) over the vertices exceeds kDistanceTolerance (that gap is an exact
// lower bound on the distance, up to the round-off of the dot products). Polytopes closer than
// that always count as overlapping (touching is contact, conservatively), and so may polytopes a
// little further apart: those whose GJK closest points are within 1e-7 m while the certificate does
// not confirm their distance to within kDistanceTolerance (at such gaps the round-off of GJK's
// direction can tilt the axis by more than the tolerance over a face; libccd's GJK, which decided
// this before, called contact within about 1.5e-8 m / size), and those whose GJK distance is
// certified to within kDistanceTolerance but whose bound does not exceed it (at most 2
// kDistanceTolerance apart). The reported distance is GJK's |point_b - point_a| when it is within
// kDistanceTolerance of the certified lower bound; otherwise (GJK stalled) the lower bound itself.
// So distance <= true distance + kDistanceTolerance always, and distance > kDistanceTolerance
// whenever separated.
#pragma once

#include "kernels/convex_polytope.h"
#include "kernels/vec3.h"

namespace cellwatch {

enum class DistanceStatus {
  separated,    // distance > kDistanceTolerance, certified; witnesses are the closest points
  overlapping,  // the polytopes touch or overlap (or nearly: see above); distance is 0
  failed,       // GJK did not converge, or an input was empty or had a coordinate that is not
                // finite or beyond kMaxCoordinate: unsafe
};

const char* to_string(DistanceStatus status);

struct DistanceResult {
  DistanceStatus status = DistanceStatus::failed;
  double distance = 0;  // metres; 0 unless separated
  // Points on a and b (world frame) when separated: GJK's closest points. Their separation equals
  // `distance` unless GJK stalled, in which case it is an upper bound and `distance` the lower one.
  Vec3 point_a, point_b;
};

// Separation distance. Never larger than the true distance by more than kDistanceTolerance.
inline constexpr double kDistanceTolerance = 1e-9;
DistanceResult distance(const ConvexPolytope& a, const ConvexPolytope& b);

enum class OverlapStatus {
  disjoint,     // certified separated (as DistanceStatus::separated)
  overlapping,  // touching, overlapping or nearly (as DistanceStatus::overlapping)
  failed,       // no decision (GJK did not converge) or an unusable input (as above): unsafe
};
const char* to_string(OverlapStatus status);

// The overlap decision of distance() (the same GJK run), without the witness points.
OverlapStatus overlap(const ConvexPolytope& a, const ConvexPolytope& b);

struct Penetration {
  OverlapStatus status = OverlapStatus::failed;
  double depth = 0;  // metres a must move along `direction` to separate (to touching contact)
  Vec3 direction;    // unit
  Vec3 position;     // a point in the overlap
};
namespace detail {
// The GJK distance run distance() builds on, for validation tests (against FCL's GJK and the
// exact distance) and bench/gjk_bench.cpp: status separated with `distance` = |point_b - point_a|
// when the run finished; failed otherwise (contact, no convergence, unusable input).
DistanceResult own_gjk(const ConvexPolytope& a, const ConvexPolytope& b);
}  // namespace detail

// MPR penetration (libccd's ccdMPRPenetration) when overlap() says overlapping: MPR's estimate of
// the depth along its portal normal, not necessarily the minimum translation. Touching contact
// without depth gives depth 0.
Penetration penetration(const ConvexPolytope& a, const ConvexPolytope& b);

}  // namespace cellwatch
