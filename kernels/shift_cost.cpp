// SIMD shift costs, compiled once per Highway target (foreach_target.h re-includes this file).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/shift_cost.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "kernels/shift_cost.h"

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Row v's pixels 1 .. width-2 (stride 1): whole vectors in SIMD, the tail by the scalar rule.
// Per-lane float sums over one row (at most width / lanes terms of at most 1 each) go to double
// at the row's end.
void ShiftCostsRow(const ShiftCostInput& in, int v, ShiftCosts& out) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const std::size_t n = hn::Lanes(df);
  const std::size_t w = static_cast<std::size_t>(in.shape.width);
  const std::size_t row = static_cast<std::size_t>(v) * w;
  const float* ref[3] = {in.reference.data() + row - w, in.reference.data() + row, in.reference.data() + row + w};
  const bool known = !in.ids.empty();
  const std::int32_t* ids[3] = {};
  if (known) ids[0] = in.ids.data() + row - w, ids[1] = in.ids.data() + row, ids[2] = in.ids.data() + row + w;
  const auto lo = hn::Set(df, in.min_range), hi = hn::Set(df, in.max_range), one = hn::Set(df, 1.0f);
  const auto zero = hn::Zero(df);
  const auto no_id = hn::Set(di, in.no_id);
  decltype(hn::Zero(df)) acc[9];
  for (auto& a : acc) a = zero;
  std::size_t compared = 0, u = 1;
  for (; u + n + 1 <= w; u += n) {  // lanes u .. u+n-1, all <= w-2
    const auto d = hn::LoadU(df, in.depth.data() + row + u);
    const auto inv = hn::LoadU(df, in.inv_tol.data() + row + u);
    auto m = hn::And(hn::Gt(inv, zero), hn::And(hn::Gt(d, lo), hn::Le(d, hi)));
    if (known) {
      auto any = hn::Ne(hn::LoadU(di, ids[0] + u - 1), no_id);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) any = hn::Or(any, hn::Ne(hn::LoadU(di, ids[r] + u - 1 + c), no_id));
      m = hn::AndNot(hn::RebindMask(df, any), m);
    }
    if (hn::AllFalse(df, m)) continue;
    compared += hn::CountTrue(df, m);
    for (int r = 0, k = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c, ++k) {
        const auto cost = hn::Min(hn::Mul(hn::Abs(hn::Sub(d, hn::LoadU(df, ref[r] + u - 1 + c))), inv), one);
        acc[k] = hn::Add(acc[k], hn::IfThenElseZero(m, cost));
      }
  }
  HWY_ALIGN float lanes[hn::MaxLanes(df)];
  for (int k = 0; k < 9; ++k) {
    hn::Store(acc[k], df, lanes);
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += lanes[i];
    out.cost[k] += sum;
  }
  out.compared += static_cast<int>(compared);
  for (; u + 1 < w; ++u) out.compared += detail::add_pixel_shift_costs(in, static_cast<int>(u), v, out.cost.data());
}

void ShiftCostRows(const ShiftCostInput& in, ShiftCosts& out) {
  for (int v = 1; v + 1 < in.shape.height; ++v) ShiftCostsRow(in, v, out);
}

int CountInRange(const float* depth, std::size_t size, float lo, float hi) {
  const hn::ScalableTag<float> df;
  const std::size_t n = hn::Lanes(df);
  const auto vlo = hn::Set(df, lo), vhi = hn::Set(df, hi);
  std::size_t count = 0, i = 0;
  for (; i + n <= size; i += n) {
    const auto d = hn::LoadU(df, depth + i);
    count += hn::CountTrue(df, hn::And(hn::Ge(d, vlo), hn::Le(d, vhi)));
  }
  for (; i < size; ++i) count += depth[i] >= lo && depth[i] <= hi;
  return static_cast<int>(count);
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cellwatch {

HWY_EXPORT(ShiftCostRows);
HWY_EXPORT(CountInRange);

bool shift_costs(const ShiftCostInput& in, ShiftCosts& out) {
  if (in.stride != 1) return reference::shift_costs(in, out);  // a sparse grid: no full vectors
  out = ShiftCosts{};
  if (!detail::fits_shift_input(in)) return false;
  HWY_DYNAMIC_DISPATCH(ShiftCostRows)(in, out);
  return true;
}

int count_in_range(std::span<const float> depth, float lo, float hi) {
  return HWY_DYNAMIC_DISPATCH(CountInRange)(depth.data(), depth.size(), lo, hi);
}

}  // namespace cellwatch
#endif  // HWY_ONCE
