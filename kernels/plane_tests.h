// Whether a point lies within a tolerance of every plane of a convex polytope (its half-spaces
// dot(normal, p) <= offset pushed out by the tolerance): the known space's containment tests
// (engine/known_space.h) and the clipper's inside test ask it millions of times per cycle with
// eight sensors. SIMD over the planes (runtime dispatch, kernels/simd_targets.h; the planes are
// read as they are stored, four doubles each) with a scalar reference in namespace `reference`.
// Each plane's value is Plane::signed_distance (no fused multiply-add), so both give the same
// answer, and the same first plane, on every target.
#pragma once

#include <cstddef>
#include <span>

#include "kernels/convex_polytope.h"
#include "kernels/vec3.h"

namespace cellwatch {

// The index of the first plane (in order) with signed_distance(p) > tolerance; planes.size()
// when p is within every one.
std::size_t first_plane_beyond(std::span<const Plane> planes, const Vec3& p, double tolerance);

inline bool within_planes(std::span<const Plane> planes, const Vec3& p, double tolerance) {
  return first_plane_beyond(planes, p, tolerance) == planes.size();
}

// The index of the first plane that some point of `box` may lie beyond by more than the
// tolerance, less a margin of 10^-12 of the plane's scale (|n.c| + |n|.h + |offset|, c and h
// the box's centre and half sizes) that covers every round-off: when none does (planes.size()),
// first_plane_beyond finds no plane for any point of the box either, so a polytope whose box
// passes is within the planes vertex by vertex. The shortcut of containment tests; an empty or
// infinite box gives 0 (ask the vertices; with no planes that is within, as for a vertex).
std::size_t first_plane_beyond_box(std::span<const Plane> planes, const Aabb& box, double tolerance);

inline bool box_within_planes(std::span<const Plane> planes, const Aabb& box, double tolerance) {
  return first_plane_beyond_box(planes, box, tolerance) == planes.size();
}

namespace reference {
std::size_t first_plane_beyond(std::span<const Plane> planes, const Vec3& p, double tolerance);
std::size_t first_plane_beyond_box(std::span<const Plane> planes, const Aabb& box, double tolerance);
}  // namespace reference

}  // namespace cellwatch
