// The interval of x that a row of points (y and z fixed) keeps inside a set of half-spaces: the
// voxel layer's inner loop (engine/voxel_occupancy.h), one call per row of voxel centres. The
// half-spaces come as columns, the row's y term already folded in: t[q] = c_q - n_y,q y, so that
// half-space q holds (x, z) when x n_x,q + z n_z,q <= t[q]. They are ordered by the sign of n_x:
// [0, upper) n_x > 0 (upper bounds on x), [upper, lower) n_x < 0 (lower bounds), [lower, count)
// n_x = 0 (no bound on x: the row is in or out). inv_nx[q] = 1 / n_x,q (unused for the flat ones).
// Each bound is (t[q] - n_z,q z) * inv_nx[q], rounded alike on every target (no fused
// multiply-add), and the minimum and maximum are exact, so the SIMD kernel (runtime dispatch,
// kernels/simd_targets.h) and the scalar reference in namespace `reference` agree bit for bit.
// Inputs must be finite.
#pragma once

namespace cellwatch {

struct RowPlanes {
  const double* t;
  const double* nz;
  const double* inv_nx;
  int upper = 0, lower = 0, count = 0;
};

// lo > hi when no x is kept (a flat half-space excludes the row, or the bounds cross); with no
// bound on a side, that side is -inf (lo) or +inf (hi).
struct RowInterval {
  double lo, hi;
};

RowInterval row_interval(const RowPlanes& planes, double z);

namespace reference {
RowInterval row_interval(const RowPlanes& planes, double z);
}  // namespace reference

}  // namespace cellwatch
