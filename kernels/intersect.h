// Convex intersection by plane clipping: the hot-path operation of fusion (thousands of calls per
// cycle), so it works in place on reusable buffers and does not allocate once warmed up.
#pragma once

#include <vector>

#include "kernels/convex_polytope.h"

namespace cellwatch {

// Tolerance of clipping, in metres: every clip plane is pushed outward by this much, so a result
// is never smaller than the exact intersection (touching polytopes give a sliver, not nothing).
inline constexpr double kClipTolerance = 1e-9;

// Holds scratch buffers between calls; one per thread.
class PolytopeClipper {
 public:
  // Clips `p` to the halfspace plane.normal . x <= plane.offset + tolerance. Returns false (and
  // leaves `p` empty) when nothing remains.
  bool clip(ConvexPolytope& p, const Plane& plane, double tolerance = kClipTolerance);
  // out = a ∩ b (out may not alias a or b). Returns false when the intersection is empty.
  bool intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out,
                 double tolerance = kClipTolerance);

 private:
  std::vector<double> distance_;  // per-vertex signed distance to the clip plane
  ConvexPolytope work_;
};

// Convenience wrapper with its own clipper (allocates; not for the per-cycle path).
bool intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out,
               double tolerance = kClipTolerance);

}  // namespace cellwatch
