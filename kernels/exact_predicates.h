// Exact-sign geometric predicates on double coordinates, for algorithms whose combinatorics must
// not depend on round-off (the own convex hull): a floating-point filter decides almost every
// call, exact expansion arithmetic (Shewchuk's two-sum and two-product) the nearly degenerate rest.
// No allocation, no global state, no FMA needed.
#pragma once

#include "kernels/vec3.h"

namespace cellwatch {

// Sign (+1, 0, -1) of dot(cross(b - a, c - a), p - a), exactly: +1 when p lies on the side the
// normal of the counter-clockwise triangle (a, b, c) points to. Inputs must be finite and at most
// kMaxCoordinate (convex_polytope.h) in magnitude.
int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p);

// cross(b - a, c - a) with every component within about one unit in the last place (plus
// 3 eps^2 |b - a| |c - a|), also for slivers whose naive cross product is mostly round-off: the
// differences are kept exact and the products split.
Vec3 accurate_cross(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace cellwatch
