// The largest dot product of a direction with points stored by coordinate columns: the support
// value a hull refit (kernels/hull_template.h) computes for every face over every point. SIMD
// (runtime dispatch, kernels/simd_targets.h) with a scalar reference in namespace `reference`;
// each point's value is (n.x x + n.y y) + n.z z, rounded alike on every target (no fused
// multiply-add), and the maximum is exact, so both agree bit for bit. -inf for no points; points
// must be finite.
#pragma once

#include <cstddef>

#include "kernels/vec3.h"

namespace cellwatch {

double largest_dot(const Vec3& n, const double* x, const double* y, const double* z, std::size_t count);

namespace reference {
double largest_dot(const Vec3& n, const double* x, const double* y, const double* z, std::size_t count);
}  // namespace reference

}  // namespace cellwatch
