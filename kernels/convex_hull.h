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
                  // HullOptions::thickness in every direction it lacked (a superset of the hull).
                  // Also when qhull cannot resolve a nearly flat input: then `out` is the prism
                  // over the points' planar hull across their thinnest extent, plus thickness.
  empty_input,    // no points: `out` is empty
  invalid_input,  // a coordinate is NaN, infinite or beyond kMaxCoordinate: `out` is empty
  failed,         // qhull failed: `out` is empty; callers treat this as unsafe
};

const char* to_string(HullStatus status);

struct HullOptions {
  // Metres added around degenerate inputs (see HullStatus::thickened).
  double thickness = 1e-6;
};

// The smallest convex polytope containing every point, with merged (polygonal) coplanar faces,
// each counter-clockwise seen from outside. Conservative: every input point satisfies every output
// plane (offsets are pushed out to qhull's outer planes: each facet's maxoutside, checked over all
// points, plus qhull's distance round-off), and every output vertex is an input point except for
// thickened results. "Degenerate" means: all points within thickness/2 of the first one, or of the
// line through it and the farthest point, or spanning less than `thickness` across the plane
// through those and the point farthest from that line. Reuses `out`'s capacity; qhull's own
// allocations are freed per call.
HullStatus convex_hull(std::span<const Vec3> points, ConvexPolytope& out, const HullOptions& options = {});

}  // namespace cellwatch
