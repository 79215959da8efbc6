// Collision geometry of robot links: the shapes a link is made of (meshes and URDF primitives), the
// link's convex hull, and inflation of a hull by a safety margin.
//
// Conservativeness: safety zones must contain the robot, so every polyhedral stand-in for a curved
// primitive is circumscribed (it contains the exact shape), a non-convex mesh becomes its convex hull
// (a superset of the mesh's solid), and inflation contains the Minkowski sum with the margin ball.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "kernels/convex_hull.h"
#include "kernels/convex_polytope.h"
#include "kernels/pose.h"
#include "kernels/vec3.h"
#include "sensors/shape.h"

namespace cellwatch {

// One collision element of a link (a URDF <collision>, or a box of a DH model): an exact shape
// (sensors/shape.h: box, sphere, cylinder, capsule or triangle mesh) at a pose in the link frame.
// The robot scene renders the exact shape; hulls and zones use append_conservative_points().
struct CollisionShape {
  Shape shape;    // in the shape frame S
  Pose X_LS;      // S in the link frame L
  std::string source;  // mesh file, or the primitive's name, for messages
};

// Segments of the polygon that circumscribes a cylinder's circle, and subdivision level of the
// icosphere that circumscribes spheres and capsule caps (162 vertices): the points' hull exceeds
// the exact primitive by at most radius * (1 / cos(pi / 32) - 1) = 0.5 % of the radius for
// cylinders and radius * (unit_ball_cover(2).circumradius - 1) = 1.8 % for round parts.
inline constexpr int kCylinderSegments = 32;
inline constexpr int kSphereSubdivisions = 2;

// Appends X * p for points p whose convex hull contains the shape: box corners, a circumscribed
// prism for cylinders, circumscribed icospheres for spheres (two for capsules), the vertices of a
// mesh (its hull contains the mesh's solid, convex or not).
void append_conservative_points(const Shape& shape, const Pose& X, std::vector<Vec3>& out);

// A polyhedron that contains the unit ball: an icosphere (icosahedron subdivided `subdivisions`
// times, vertices on the sphere) scaled so that every face plane is at distance >= 1 from the centre.
struct BallCover {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  double circumradius = 1;  // distance of every vertex from the centre (> 1)
};
const BallCover& unit_ball_cover(int subdivisions);

// Subdivisions of the ball cover used for inflation: 42 vertices, circumradius 1.0705, so zones
// exceed the exact Minkowski sum by at most 7 % of the margin (3.5 mm at 5 cm). Level 2 (162
// vertices, 1.018) would cost about 5x the load time and 1.5x the zone vertices.
inline constexpr int kInflationSubdivisions = 1;

// The convex hull of every shape's conservative points, in the link frame (an empty polytope for a link
// without shapes). A non-convex mesh becomes its hull: a superset, which is what safety zones need.
HullStatus link_hull(std::span<const CollisionShape> shapes, ConvexPolytope& out);

// out ⊇ p ⊕ B(margin), computed as the hull of {v + margin * c}: v over p's vertices, c over the
// unit ball cover's vertices. This is exactly p ⊕ (margin * cover), and margin * cover ⊇ B(margin),
// so out contains every point within `margin` of p. Unlike pushing p's face planes out by `margin`
// (whose excess grows without bound at sharp vertices and edges), the excess is uniform: every
// point of out lies within margin * circumradius of p (inflation_excess_bound). margin == 0 copies p.
// Load-time routine (qhull allocates).
HullStatus inflate(const ConvexPolytope& p, double margin, ConvexPolytope& out,
                   int subdivisions = kInflationSubdivisions);

// A coarser stand-in for p with fewer vertices: the hull of representatives of p's vertices chosen by
// farthest-point sampling until every vertex of p is within `tolerance` of a representative. Sets
// `deviation` to the largest such distance (<= tolerance); then p ⊆ out ⊕ B(deviation) (p is the
// hull of its vertices, and out ⊕ B(deviation) is convex and contains them) and out ⊆ p, so
// inflate(out, margin + deviation) ⊇ p ⊕ B(margin) at an extra excess of at most deviation.
// Load-time routine.
HullStatus simplify_hull(const ConvexPolytope& p, double tolerance, ConvexPolytope& out, double& deviation);

// How much further than `margin` a point of inflate(p, margin) can be from p (Hausdorff excess).
double inflation_excess_bound(double margin, int subdivisions = kInflationSubdivisions);

// Volume of p ⊕ B(s) by Steiner's formula for polytopes: V + A s + M s^2 + 4/3 pi s^3 with A the
// surface area and M = 1/2 sum over edges of length * (angle between the two face normals). Used to
// bound inflation: vol(p ⊕ B(m)) <= vol(inflate(p, m)) <= vol(p ⊕ B(m * circumradius)).
double ball_sum_volume(const ConvexPolytope& p, double s);

}  // namespace cellwatch
