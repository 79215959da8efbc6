// Passes over points stored by coordinate columns (x[], y[], z[]), the inner loops of the hull
// refit (kernels/hull_template.h: the support value of every face over every point) and of the
// polytope clipper (kernels/intersect.h: every vertex's distance to a clip plane, the vertices'
// box after a cut). SIMD (runtime dispatch, kernels/simd_targets.h) with a scalar reference in
// namespace `reference`; each point's value is ((n.x x + n.y y) + n.z z) [- level], rounded alike
// on every target (no fused multiply-add), and minima and maxima are exact, so both agree bit for
// bit. Points must be finite.
#pragma once

#include <cstddef>

#include "kernels/vec3.h"

namespace cellwatch {

// The largest (n.x x + n.y y) + n.z z over the points; -inf for none.
double largest_dot(const Vec3& n, const double* x, const double* y, const double* z, std::size_t count);

// out[i] = ((n.x x[i] + n.y y[i]) + n.z z[i]) - level for every point; returns the largest out[i]
// (-inf for none).
double plane_distances(const Vec3& n, double level, const double* x, const double* y, const double* z,
                       std::size_t count, double* out);

// The points' box: lo and hi per coordinate (count >= 1).
void column_bounds(const double* x, const double* y, const double* z, std::size_t count, Vec3& lo, Vec3& hi);

namespace reference {
double largest_dot(const Vec3& n, const double* x, const double* y, const double* z, std::size_t count);
double plane_distances(const Vec3& n, double level, const double* x, const double* y, const double* z,
                       std::size_t count, double* out);
void column_bounds(const double* x, const double* y, const double* z, std::size_t count, Vec3& lo, Vec3& hi);
}  // namespace reference

}  // namespace cellwatch
