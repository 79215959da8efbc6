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
  // Clips `p` to the box (its six halfspaces, each pushed out by tolerance). An empty box empties p.
  bool clip(ConvexPolytope& p, const Aabb& box, double tolerance = kClipTolerance);
  // out = a ∩ b (out may not alias a or b). Returns false when the intersection is empty.
  // a ∩ b ⊆ out, every vertex of out lies in the one of a and b that was clipped (clips_first, up to round-off)
  // and within 1.5 tolerance of the other one's planes; out.validate(4 * tolerance) passes for
  // inputs that pass validate(tolerance / 4).
  bool intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out,
                 double tolerance = kClipTolerance);
  // intersect(), which stops early when `settled(box)` accepts a box around a ∩ b, asked after
  // each cut: the box of what is left of the clipped polytope (cuts only remove) within the other's
  // box. It holds all of a ∩ b (out's vertices may lie in the tolerance band beyond it), so a
  // caller that decides on a box around the intersection decides before the last cuts (out is
  // then unspecified).
  enum class Outcome { empty, intersected, settled };
  template <class Settled>
  Outcome intersect_unless(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out, Settled&& settled,
                           double tolerance = kClipTolerance) {
    const ConvexPolytope* other = nullptr;
    const Start start = start_intersection(a, b, out, tolerance, other);
    if (start != Start::clip) return start == Start::empty ? Outcome::empty : Outcome::intersected;
    const Aabb other_box = other->bounds().inflated(tolerance);  // b's planes may lie a round-off beyond its vertices
    for (const Plane& pl : other->planes()) {
      const Result r = cut_or_keep(pl, tolerance);
      if (r == Result::empty) return Outcome::empty;
      if (r == Result::clipped && settled(bounds_.intersection(other_box))) return Outcome::settled;
    }
    store(out);
    return Outcome::intersected;
  }

 private:
  // The polytope being clipped, kept between the planes of one intersect() so that a cut only
  // touches the faces around its outside vertices (found through per-vertex incidence lists):
  // removed vertices and faces become tombstones, rewritten faces go to the end of the index pool,
  // and compaction happens when garbage piles up or on store(). Coordinates are stored as arrays
  // per axis so that the distance pass over all vertices vectorises.
  struct Face {
    int begin, size;  // indices in pool_
    Plane plane;
    bool alive;
  };
  struct Incidence {
    int face, next;  // next entry of the same vertex, -1 at the end
  };
  enum class Result { unchanged, clipped, empty, failed };
  enum class Start { empty, done, clip };
  // intersect()'s tests before the cuts: empty, done (out is the intersection: one contains the
  // other), or clip (the subject loaded, `other` the polytope whose planes cut it, tolerance
  // sanitised).
  Start start_intersection(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out, double& tolerance,
                           const ConvexPolytope*& other);
  void load(const ConvexPolytope& p);
  void store(ConvexPolytope& out);
  void compact();
  // bounds_ = the live vertices' box, after a cut: the next cuts' box test (which can only skip a
  // distance pass that would find every vertex inside, or every one outside) then rejects more
  // planes, with the same results as the full pass.
  void refit_bounds();
  void rebuild_incidence();
  size_t alive_indices() const;  // the live faces' index count (sizes lists written at once)
  int add_vertex(const Vec3& p);
  Vec3 vertex(int i) const { return {x_[i], y_[i], z_[i]}; }
  Result cut(const Plane& plane, double tolerance, bool on_class);
  Result cut_or_keep(const Plane& plane, double tolerance);
  int cut_vertex(int inside, int outside);
  bool add_cap_edge(int from, int to);
  void end_cut();

  std::vector<double> x_, y_, z_;  // vertex coordinates; a dead vertex repeats a live one's
  std::vector<signed char> side_;  // per vertex: dead, or its class for the current cut
  signed char new_class_ = 0;      // the class of the current cut's new vertices
  std::vector<double> distance_;   // per vertex: signed distance to the pushed clip plane
  std::vector<int> incident_;      // per vertex: first entry in incidence_, -1 if none
  std::vector<Incidence> incidence_;
  std::vector<Face> face_;
  std::vector<int> face_mark_;     // per face: the cut that last visited it
  std::vector<int> pool_, spare_pool_;
  Aabb bounds_;  // the live vertices' box (refitted after every cut)
  int live_vertices_ = 0, live_faces_ = 0, cut_count_ = 0;
  long live_indices_ = 0;

  // Per-cut scratch, reset through the lists of what was touched.
  struct Cut {
    int outside;  // the edge's outside vertex
    int vertex;   // the new vertex on the edge
    int next;     // next cut from the same inside vertex, -1 at the end
  };
  std::vector<int> outside_;    // the current cut's outside vertices
  std::vector<int> first_cut_;  // per vertex: first entry in cuts_ from this inside vertex, or -1
  std::vector<int> cut_from_;   // inside vertices with cuts
  std::vector<Cut> cuts_;
  std::vector<int> cap_next_;   // per vertex: next vertex along the cap's boundary, or -1
  std::vector<int> cap_start_;  // sources of cap edges
  std::vector<std::pair<int, Face>> undo_;     // faces changed by the current cut, as they were
  std::vector<std::pair<int, int>> pending_;   // (vertex, face) incidences the cut adds
  std::vector<int> polygon_;
  std::vector<int> remap_;
};

// Which of a and b PolytopeClipper::intersect clips by the other's planes (true: a): the one with
// the smaller bounding box (equal boxes: the fewer vertices times the other's planes).
bool clips_first(const ConvexPolytope& a, const ConvexPolytope& b);

// Convenience wrapper with its own clipper (allocates; not for the per-cycle path).
bool intersect(const ConvexPolytope& a, const ConvexPolytope& b, ConvexPolytope& out,
               double tolerance = kClipTolerance);

}  // namespace cellwatch
