// Random shapes and samples for the geometry property suites.
#pragma once

#include <random>
#include <vector>

#include "kernels/convex_polytope.h"
#include "kernels/pose.h"

namespace cellwatch::testing {

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi);
Vec3 uniform_in_box(Rng& rng, const Aabb& box);
Vec3 uniform_on_sphere(Rng& rng);
Mat3 random_rotation(Rng& rng);

// Point clouds: `n` points on a sphere (sphere-like), uniformly in a box (cube-like), and in an
// ellipse of the given relative thickness (flat-ish), each centred at `centre` with a random
// orientation.
std::vector<Vec3> sphere_cloud(Rng& rng, int n, const Vec3& centre, double radius);
std::vector<Vec3> cube_cloud(Rng& rng, int n, const Vec3& centre, double half_size);
std::vector<Vec3> flat_cloud(Rng& rng, int n, const Vec3& centre, double radius, double relative_thickness);

// Random convex polytopes around `centre`: oriented boxes, hulls of sphere-like, cube-like and
// flat-ish clouds (the kind picked at random). Hulls come from convex_hull (tested on its own).
enum class Shape { box, sphere_hull, cube_hull, flat_hull };
ConvexPolytope random_box(Rng& rng, const Vec3& centre, double max_size);
ConvexPolytope random_polytope(Rng& rng, const Vec3& centre, double size, Shape shape);
ConvexPolytope random_polytope(Rng& rng, const Vec3& centre, double size);
ConvexPolytope hull_of(const std::vector<Vec3>& points);

// An axis-aligned box with corners on a half-unit grid in [-2, 4.5]^3: exact ties everywhere
// (coplanar and parallel faces, coinciding edge lines, faces meeting at corners).
ConvexPolytope grid_box(Rng& rng);

// Area-weighted uniform samples on the surface, plus every vertex.
std::vector<Vec3> surface_samples(Rng& rng, const ConvexPolytope& p, int n);
double surface_area(const ConvexPolytope& p);

ConvexPolytope translated(const ConvexPolytope& p, const Vec3& t);

}  // namespace cellwatch::testing
