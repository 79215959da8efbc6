// Convex intersection by plane clipping: the hot-path operation of fusion (thousands of calls per
// cycle), so it works in place on reusable buffers and does not allocate once warmed up.
//
// Tolerance, exactly. Clipping p by the plane n.x <= d with tolerance t keeps the halfspace
// n.x <= d + t (the plane pushed outward by t). Each vertex gets one class from its signed
// distance s = n.v - (d + t): inside (s < -t/2), on (|s| <= t/2) or outside (s > t/2). Inside and
// on vertices are kept unchanged; outside vertices are removed; only edges from an inside to an
// outside vertex get a new vertex (at s = 0), so no new vertex lands within t/2 of a kept one
// (nearly coincident vertices are merged into the kept vertex rather than created). Hence
//     p ∩ {n.x <= d}  ⊆  clip(p)  ⊆  p ∩ {n.x <= d + 1.5 t}
// for the polytope spanned by the vertices and for its planes alike (up to the round-off of the
// new vertices' coordinates): the result is never smaller than the exact one, touching polytopes
// give a sliver of thickness up to 1.5 t, and a polytope lying beyond d + t/2 gives nothing. The
// new face's plane is (n, d + t), pushed further out if an on vertex lies beyond it. Every other
// plane of the result is one of p's planes, unchanged, and every vertex is a vertex of p or a point
// on one of p's edges. If a cut cannot be closed into a valid polytope (only possible when p is
// not convex within the tolerance), the clip is retried without the on class, and if that fails
// too, p is left unchanged (a superset, so still conservative).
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
  // leaves `p` empty) when nothing remains. A plane with a non-finite or zero normal or a
  // non-finite offset leaves `p` unchanged (conservative). `plane.normal` must be unit length.
  bool clip(ConvexPolytope& p, const Plane& plane, double tolerance = kClipTolerance);
  // out = a ∩ b (out may not alias a or b). Returns false when the intersection is empty.
  // a ∩ b ⊆ out, every vertex of out lies in the one of a and b that was clipped (up to round-off)
  // and within 1.5 tolerance of the other one's planes; out.validate(4 * tolerance) passes for
  // inputs that pass validate(tolerance / 4).
  bool intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out,
                 double tolerance = kClipTolerance);

 private:
  enum class Result { unchanged, clipped, empty, failed };
  Result clip_once(ConvexPolytope& p, const Plane& plane, double tolerance, bool on_class);
  int cut_vertex(const ConvexPolytope& p, int inside, int outside);

  struct Cut {
    int outside;  // the edge's outside vertex (old index)
    int vertex;   // new vertex on the edge (index in work_)
    int next;     // next cut from the same inside vertex, -1 at the end
  };
  std::vector<double> distance_;   // per-vertex signed distance to the pushed clip plane
  std::vector<signed char> side_;  // per-vertex class: -1 inside, 0 on, +1 outside
  std::vector<int> remap_;         // old vertex -> vertex of work_, -1 when removed
  std::vector<int> first_cut_;     // old inside vertex -> first entry in cuts_, -1 if none
  std::vector<Cut> cuts_;
  std::vector<int> polygon_;       // the face being rebuilt
  std::vector<int> cap_next_;      // cap boundary: vertex of work_ -> next one, -1 if none
  std::vector<int> cap_start_;     // sources of cap edges, in insertion order
  ConvexPolytope work_;
};

// Convenience wrapper with its own clipper (allocates; not for the per-cycle path).
bool intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out,
               double tolerance = kClipTolerance);

}  // namespace cellwatch
