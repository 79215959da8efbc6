// Scalar reference for kernels/shift_cost.h.
#include "kernels/shift_cost.h"

namespace cellwatch::reference {

bool shift_costs(const ShiftCostInput& in, ShiftCosts& out) {
  out = ShiftCosts{};
  if (!detail::fits_shift_input(in)) return false;
  for (int v = 1; v + 1 < in.shape.height; v += in.stride)
    for (int u = 1; u + 1 < in.shape.width; u += in.stride)
      out.compared += detail::add_pixel_shift_costs(in, u, v, out.cost.data());
  return true;
}

int count_in_range(std::span<const float> depth, float lo, float hi) {
  int n = 0;
  for (const float d : depth) n += d >= lo && d <= hi;
  return n;
}

}  // namespace cellwatch::reference
