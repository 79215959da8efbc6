// Camera integrity's per-pixel passes (engine/camera_integrity.h): the truncated cost of a frame
// against a learned reference at its own position and shifted by one pixel in each of the 8
// directions, and the count of pixels whose reading lies in a range.
//
// Cost of shift k = (du, dv) at a compared pixel p = (u, v): min(|d(p) - ref(u+du, v+dv)| *
// inv_tol(p), 1). A pixel is compared when inv_tol(p) > 0 (the caller sets 0 where the reference
// is not stable), its reading lies in (min_range, max_range] (NaN fails), and no pixel of its 3x3
// window has a known id (ids empty: none known). A reference of +inf (not learned) costs 1.
// Pixels on the image border are never compared (their window leaves the image); `stride` > 1
// compares every stride-th pixel of every stride-th row, starting at (1, 1).
//
// SIMD (runtime dispatch) with a scalar reference in namespace `reference`. Both compute each
// pixel's cost in float; they sum in different orders (the SIMD version per lane and row, then in
// double), so the costs agree to float rounding, the counts exactly. Allocation-free; false, and
// nothing done, when a buffer does not fit `shape`.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include "kernels/image_shape.h"

namespace cellwatch {

struct ShiftCostInput {
  ImageShape shape;
  std::span<const float> depth, reference, inv_tol;
  std::span<const std::int32_t> ids;  // empty: no known bodies
  std::int32_t no_id = -1;            // the id of "no known body"
  float min_range = 0, max_range = 0;
  int stride = 1;
};

struct ShiftCosts {
  std::array<double, 9> cost{};  // k = (dv + 1) * 3 + (du + 1); k = 4 is the unshifted cost
  int compared = 0;
};

bool shift_costs(const ShiftCostInput& in, ShiftCosts& out);

// Pixels with lo <= depth <= hi (NaN never counts).
int count_in_range(std::span<const float> depth, float lo, float hi);

namespace detail {
// Pixel (u, v)'s share, shared by the reference and the SIMD version's row tails: adds its 9
// costs to `cost` and returns true when the pixel is compared.
template <class Sum>
bool add_pixel_shift_costs(const ShiftCostInput& in, int u, int v, Sum* cost) {
  const int w = in.shape.width;
  const auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * w + x; };
  const std::size_t p = at(u, v);
  const float d = in.depth[p], inv = in.inv_tol[p];
  if (!(inv > 0) || !(d > in.min_range && d <= in.max_range)) return false;
  for (int dv = -1; dv <= 1 && !in.ids.empty(); ++dv)
    for (int du = -1; du <= 1; ++du)
      if (in.ids[at(u + du, v + dv)] != in.no_id) return false;
  int k = 0;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du, ++k) {
      const float c = std::fabs(d - in.reference[at(u + du, v + dv)]) * inv;
      cost[k] += c < 1.0f ? c : 1.0f;
    }
  return true;
}

inline bool fits_shift_input(const ShiftCostInput& in) {
  const ImageShape& s = in.shape;
  return fits(s, in.depth) && fits(s, in.reference) && fits(s, in.inv_tol) &&
         (in.ids.empty() || fits(s, in.ids)) && in.stride >= 1;
}
}  // namespace detail

namespace reference {
bool shift_costs(const ShiftCostInput& in, ShiftCosts& out);
int count_in_range(std::span<const float> depth, float lo, float hi);
}  // namespace reference

}  // namespace cellwatch
