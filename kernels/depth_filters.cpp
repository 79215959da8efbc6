// SIMD depth filters, compiled once per Highway target (foreach_target.h re-includes this file).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/depth_filters.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "kernels/depth_filters.h"
#include "kernels/stencil3x3-inl.h"

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class D>
HWY_INLINE hn::Mask<D> ValidDepth(D d, hn::Vec<D> v) {
  return hn::And(hn::Gt(v, hn::Zero(d)), hn::Lt(v, hn::Set(d, std::numeric_limits<float>::infinity())));
}

// kGate = false skips the range gate (an infinite gate accepts every valid neighbour anyway).
template <bool kGate>
struct MeanKernel {
  DepthMeanConfig config;

  template <class D>
  HWY_INLINE hn::Vec<D> operator()(D d, const float* above, const float* row,
                                   const float* below) const {
    const auto centre = hn::LoadU(d, row + 1);
    const auto centre_valid = ValidDepth(d, centre);
    // An invalid centre (only used when filling) accepts every valid neighbour.
    const auto origin = hn::IfThenElseZero(centre_valid, centre);
    const auto gate = hn::IfThenElse(
        centre_valid, hn::Add(hn::Set(d, config.gate_abs), hn::Mul(hn::Set(d, config.gate_rel), centre)),
        hn::Set(d, std::numeric_limits<float>::infinity()));
    const float* rows[3] = {above, row, below};
    auto sum = hn::Zero(d);
    auto count = hn::Zero(d);
    for (int c = 0; c < 3; ++c) {
      auto column_sum = hn::Zero(d);
      auto column_count = hn::Zero(d);
      for (int r = 0; r < 3; ++r) {
        const auto n = hn::LoadU(d, rows[r] + c);
        auto use = ValidDepth(d, n);
        if (kGate) use = hn::And(use, hn::Le(hn::Abs(hn::Sub(n, origin)), gate));
        column_sum = hn::Add(column_sum, hn::IfThenElseZero(use, n));
        column_count = hn::Add(column_count, hn::IfThenElseZero(use, hn::Set(d, 1.0f)));
      }
      sum = hn::Add(sum, column_sum);
      count = hn::Add(count, column_count);
    }
    const auto wanted = config.fill_invalid ? hn::Gt(count, hn::Zero(d)) : centre_valid;
    return hn::IfThenElse(wanted, hn::Div(sum, count),
                          hn::Set(d, std::numeric_limits<float>::quiet_NaN()));
  }
};

struct FlyingKernel {
  FlyingPixelConfig config;

  template <class D>
  HWY_INLINE hn::Vec<D> operator()(D d, const float* above, const float* row,
                                   const float* below) const {
    const auto zero = hn::Zero(d);
    const auto inf = hn::Set(d, std::numeric_limits<float>::infinity());
    const auto centre = hn::LoadU(d, row + 1);
    const auto thr = hn::Add(hn::Set(d, config.jump_abs), hn::Mul(hn::Set(d, config.jump_rel), centre));
    const auto near_limit = hn::Sub(centre, thr);
    const auto far_limit = hn::Add(centre, thr);
    auto nearer = hn::Lt(zero, zero);  // all false
    auto farther = nearer;
    const auto visit = [&](const float* p) {
      const auto n = hn::LoadU(d, p);
      nearer = hn::Or(nearer, hn::And(hn::Gt(n, zero), hn::Lt(n, near_limit)));
      farther = hn::Or(farther, hn::And(hn::Gt(n, far_limit), hn::Lt(n, inf)));
    };
    visit(above + 1);
    visit(row);
    visit(row + 2);
    visit(below + 1);
    if (config.neighbourhood == Neighbourhood::k8) {
      visit(above);
      visit(above + 2);
      visit(below);
      visit(below + 2);
    }
    const auto flying = hn::And(ValidDepth(d, centre), hn::And(nearer, farther));
    return hn::IfThenElse(flying, hn::Set(d, std::numeric_limits<float>::quiet_NaN()), centre);
  }
};

void DepthMean3x3(const float* in, std::size_t width, std::size_t height,
                  const DepthMeanConfig& config, float* out) {
  const hn::ScalableTag<float> d;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  // gate_abs = +inf is no gate at all, unless gate_rel is -inf or NaN (which make it NaN).
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (config.gate_abs == kInf && config.gate_rel > -kInf) {
    ForEachWindow3x3(d, in, width, height, kNaN, out, MeanKernel<false>{config});
  } else {
    ForEachWindow3x3(d, in, width, height, kNaN, out, MeanKernel<true>{config});
  }
}

void RejectFlyingPixels(const float* in, std::size_t width, std::size_t height,
                        const FlyingPixelConfig& config, float* out) {
  const hn::ScalableTag<float> d;
  ForEachWindow3x3(d, in, width, height, std::numeric_limits<float>::quiet_NaN(), out,
                   FlyingKernel{config});
}

void RejectedPixels(const float* depth, const float* rejected, std::size_t n, std::vector<std::uint32_t>& out) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  const auto one = [&](std::size_t p) {
    if (is_positive_finite(depth[p]) && !is_positive_finite(rejected[p])) out.push_back(static_cast<std::uint32_t>(p));
  };
  std::size_t p = 0;
  for (; p + lanes <= n; p += lanes) {
    const auto m = hn::And(ValidDepth(d, hn::LoadU(d, depth + p)), hn::Not(ValidDepth(d, hn::LoadU(d, rejected + p))));
    if (hn::AllFalse(d, m)) continue;
    for (std::size_t j = 0; j < lanes; ++j) one(p + j);
  }
  for (; p < n; ++p) one(p);
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cellwatch {

HWY_EXPORT(DepthMean3x3);
HWY_EXPORT(RejectFlyingPixels);
HWY_EXPORT(RejectedPixels);

bool rejected_pixels(std::span<const float> depth, std::span<const float> rejected, std::vector<std::uint32_t>& out) {
  if (depth.size() != rejected.size()) return false;
  out.clear();
  HWY_DYNAMIC_DISPATCH(RejectedPixels)(depth.data(), rejected.data(), depth.size(), out);
  return true;
}

bool depth_mean_3x3(std::span<const float> depth, const ImageShape& shape,
                    const DepthMeanConfig& config, std::vector<float>& out) {
  if (!prepare_output(depth, shape, out)) return false;
  HWY_DYNAMIC_DISPATCH(DepthMean3x3)(depth.data(), shape.width, shape.height, config, out.data());
  return true;
}

bool reject_flying_pixels(std::span<const float> depth, const ImageShape& shape,
                          const FlyingPixelConfig& config, std::vector<float>& out) {
  if (!prepare_output(depth, shape, out)) return false;
  HWY_DYNAMIC_DISPATCH(RejectFlyingPixels)(depth.data(), shape.width, shape.height, config,
                                           out.data());
  return true;
}

}  // namespace cellwatch
#endif  // HWY_ONCE
