// Convex hull of a point set (qhull inside). Never throws and never lets a qhull error escape: the
// status says what happened. Degenerate inputs give a conservative full-dimensional result.
#pragma once

#include <span>

#include "kernels/convex_polytope.h"
#include "kernels/vec3.h"

namespace cellwatch {

enum class HullStatus {
  ok,             // `out` is the hull of the points
  thickened,      // points (nearly) coincident, collinear or coplanar: `out` is their hull grown by
                  // HullOptions::thickness in every direction it lacked (a superset of the hull)
  empty_input,    // no points: `out` is empty
  invalid_input,  // a coordinate is NaN or infinite: `out` is empty
  failed,         // qhull failed: `out` is empty; callers treat this as unsafe
};

const char* to_string(HullStatus status);

struct HullOptions {
  // Metres added around degenerate inputs (see HullStatus::thickened).
  double thickness = 1e-6;
};

// The smallest convex polytope containing every point, with merged (polygonal) coplanar faces.
// Conservative: every input point satisfies every output plane exactly (plane offsets are
// pushed out by qhull's reported rounding), and every output vertex is an input point except for
// thickened results. Reuses `out`'s capacity.
HullStatus convex_hull(std::span<const Vec3> points, ConvexPolytope& out, const HullOptions& options = {});

}  // namespace cellwatch
