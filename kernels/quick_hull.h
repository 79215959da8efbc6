// The convex hull of a point set without qhull and, once warmed up, without allocation: quickhull
// over a triangle mesh whose every combinatorial decision (is this point above that face?) is
// exact (kernels/exact_predicates.h), so coplanar, collinear and grid-aligned inputs - the normal
// case for shadow hulls - cannot break its topology. Coplanar triangles (exactly, or within the
// round-off of a point-plane distance) are merged into polygons at the end.
//
// Same contract as convex_hull() (convex_hull.h), which uses qhull and stays the reference:
// merged counter-clockwise faces; every input point satisfies every output plane in floating
// point (a face's offset is the largest over its vertices plus a margin of at least 32 eps * S,
// S the largest |x| + |y| + |z| of the input: a bound on the round-off of the face's normal and of
// a dot product, valid because every input point is inside the exact hull); every output vertex is an
// input point; degenerate inputs are thickened the same way (shared code,
// kernels/degenerate_hull.h). Faces' vertices lie within 2^11 eps * S of their plane. A build
// whose result would not meet that returns `failed` (never seen in the property suites; callers
// may fall back to convex_hull()). Expected time O(n log n) like quickhull's.
#pragma once

#include <span>
#include <vector>

#include "kernels/convex_hull.h"
#include "kernels/convex_polytope.h"
#include "kernels/degenerate_hull.h"
#include "kernels/vec3.h"

namespace cellwatch {

class QuickHull {
 public:
  HullStatus build(std::span<const Vec3> points, ConvexPolytope& out, const HullOptions& options = {});

  // Of the last build, for tests and statistics: points that became hull vertices at some stage.
  int last_insertions() const { return insertions_; }

 private:
  struct Face {
    int v[3];                  // point indices, counter-clockwise seen from outside
    int adj[3];                // face across edge v[k] -> v[(k + 1) % 3]
    Vec3 normal;               // unit
    double normal_error = 0;   // bound on |normal - exact unit normal|, in units of eps / 2
    double offset = 0;         // dot(normal, v[0])
    double area2 = 0;          // twice the area
    int outside = -1;          // first point of the list of points above this face (next_)
    int farthest = -1;         // the point of that list farthest above
    double farthest_distance = 0;
    int visited = 0, hidden = 0;  // horizon search stamps: visible / tested and not visible
    int group = -1;            // merged polygon
    bool alive = false;
  };
  struct Step {
    int face, first, k;  // depth-first horizon search: next edge (first + k) % 3 of face
  };
  struct Edge {
    int face, k;
  };
  struct AliveFace {  // a face of the finished mesh, with its area (the grouping's order)
    double area2;
    int face;
  };

  bool run();
  bool emit(ConvexPolytope& out);
  int add_face(int a, int b, int c);
  double distance(const Face& f, int p) const;
  bool above(const Face& f, int p) const;
  void assign(int p, std::span<const int> candidates);
  bool find_horizon(int start, int eye);
  void group_coplanar_faces();
  void add_group_polygon(int group, int begin, int end);

  std::span<const Vec3> p_;
  double scale_ = 0;  // largest |x| + |y| + |z|
  double tau_ = 0;    // bound on the round-off of a point-plane distance (and the merge tolerance)
  int stamp_ = 0, loop_stamp_ = 0, insertions_ = 0;

  std::vector<Face> faces_;  // the first face_count_ are this build's
  int face_count_ = 0;
  std::vector<int> free_faces_, work_, next_, visible_, new_faces_;
  std::vector<AliveFace> alive_;
  std::vector<Step> stack_;
  std::vector<Edge> horizon_, ordered_;
  std::vector<int> point_stamp_, point_slot_;      // per point, horizon and loop bookkeeping
  std::vector<int> hull_points_, valence_, first_poly_, second_poly_, out_index_;
  std::vector<unsigned char> removed_;
  std::vector<int> group_faces_, group_begin_;
  std::vector<int> poly_index_, poly_begin_, poly_size_, poly_face_;
  DegenerateHullScratch degenerate_;
};

}  // namespace cellwatch
