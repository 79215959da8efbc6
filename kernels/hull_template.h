// A convex hull's combinatorial structure (faces as lists of input point indices), reused for a
// new point set of the same size: refit() takes the recorded faces over the new points and
// certifies them, so a hull whose points moved a little (the same link swept over nearly the
// same motion as in the last cycle) costs one pass over planes and points instead of a QuickHull.
//
// Certificate (why a certified refit is the hull of the new points): each face's plane gets the
// Newell normal of its vertices in their recorded order and, as offset, the largest dot product
// over *every* input point plus QuickHull's round-off margin, so every input point satisfies every
// plane (the H-representation contains the hull). The refit is accepted only when every face's
// own vertices lie within QuickHull's face tolerance of that plane: then each face is a polygon
// in a supporting plane of the points' hull, on its boundary, oriented outwards (a reversed face
// would have the points on its outer side, far from its vertices). The faces form the closed,
// consistently oriented surface of the recorded polytope, mapped face by face
// orientation-preservingly onto the hull's boundary, so they cover all of it (a map of positive
// degree between spheres is onto), and every extreme point of the points is a face vertex: the
// V-representation is as conservative as the H-representation, up to the face tolerance, as
// with QuickHull's own output (kernels/quick_hull.h).
#pragma once

#include <span>
#include <vector>

#include "kernels/convex_polytope.h"
#include "kernels/vec3.h"

namespace cellwatch {

class HullTemplate {
 public:
  // Records `hull`, built over `points`, whose every vertex must be one of the points (bitwise, as
  // QuickHull's are). False (and empty) otherwise. Allocation-free once it has held as much.
  bool record(std::span<const Vec3> points, const ConvexPolytope& hull);
  // The points by coordinate, the refit's scratch: the caller's, so that refits of one template
  // may run in parallel.
  struct Columns {
    std::vector<double> x, y, z;
  };
  // The recorded structure over `points` (the same count as recorded), certified as above; false
  // (out unspecified) when not certified or nothing matching is recorded. Allocation-free once
  // `out` and `columns` have held this hull's points.
  bool refit(std::span<const Vec3> points, ConvexPolytope& out, Columns& columns) const;
  // Room for any hull of this many points (at most 2n - 4 triangles), so that neither record()
  // nor taking a copy of a template of the same count allocates.
  void reserve(int points);
  void clear();
  bool empty() const { return source_.empty(); }

 private:
  int point_count_ = 0;
  std::vector<int> source_;        // output vertex -> input point index
  std::vector<int> face_indices_;  // faces, in output vertex indices
  std::vector<int> face_begin_;
};

}  // namespace cellwatch
