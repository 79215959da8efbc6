// SIMD shadow intervals, compiled once per Highway target (foreach_target.h re-includes this
// file); the HWY_ONCE part at the end holds the dispatching entry points and shared setup.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/shadow_interval.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "kernels/image_shape.h"
#include "kernels/shadow_interval.h"

#include <array>
#include <cmath>
#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace cellwatch {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using VF = hn::Vec<DF>;

// Runs body(in, out_f, out_cls) on every block of Lanes(d) pixels: full blocks in place, the last
// partial block on padded local copies (inputs padded with 0), so every pixel goes through the
// same vector code. in / out_f hold one pointer per array, already offset to the block.
template <std::size_t kIn, std::size_t kOut, class Body>
HWY_INLINE void ForEachBlock(DF d, std::size_t n, const std::array<const float*, kIn>& in,
                             const std::array<float*, kOut>& out_f, std::uint8_t* out_cls,
                             const Body& body) {
  const std::size_t lanes = hn::Lanes(d);
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    std::array<const float*, kIn> block_in;
    std::array<float*, kOut> block_out;
    for (std::size_t k = 0; k < kIn; ++k) block_in[k] = in[k] + i;
    for (std::size_t k = 0; k < kOut; ++k) block_out[k] = out_f[k] + i;
    body(block_in, block_out, out_cls != nullptr ? out_cls + i : nullptr);
  }
  if (i == n) return;
  const std::size_t rest = n - i;
  HWY_ALIGN float in_copy[kIn][HWY_LANES(float)] = {};
  HWY_ALIGN float out_copy[kOut > 0 ? kOut : 1][HWY_LANES(float)];  // no zero-size array
  HWY_ALIGN std::uint8_t cls_copy[HWY_LANES(float)];
  std::array<const float*, kIn> block_in;
  std::array<float*, kOut> block_out;
  for (std::size_t k = 0; k < kIn; ++k) {
    std::memcpy(in_copy[k], in[k] + i, rest * sizeof(float));
    block_in[k] = in_copy[k];
  }
  for (std::size_t k = 0; k < kOut; ++k) block_out[k] = out_copy[k];
  body(block_in, block_out, cls_copy);
  for (std::size_t k = 0; k < kOut; ++k) std::memcpy(out_f[k] + i, out_copy[k], rest * sizeof(float));
  if (out_cls != nullptr) std::memcpy(out_cls + i, cls_copy, rest);
}

// [t_in, t_out] of unit rays against the box planes of `slab` (see shadow_interval.h); a miss
// returns t_in > t_out. Max/Min(a, b) return b on ties, like the reference's a > b ? a : b, so
// even the sign of a zero agrees.
HWY_INLINE void ClipToBox(DF d, const detail::SlabSetup& slab, const float* dx, const float* dy,
                          const float* dz, VF& t_in, VF& t_out) {
  const auto inf = hn::Set(d, std::numeric_limits<float>::infinity());
  const float* dirs[3] = {dx, dy, dz};
  VF enter[3];
  VF exit[3];
  for (int a = 0; a < 3; ++a) {
    const auto inv = hn::Div(hn::Set(d, 1.0f), hn::LoadU(d, dirs[a]));
    const auto t_lo = hn::Mul(hn::Set(d, slab.lo[a]), inv);
    const auto t_hi = hn::Mul(hn::Set(d, slab.hi[a]), inv);
    const auto negative = hn::Lt(inv, hn::Zero(d));
    const auto parallel = hn::Eq(hn::Abs(inv), inf);
    enter[a] = hn::IfThenElse(parallel, hn::Set(d, slab.parallel_enter[a]),
                              hn::IfThenElse(negative, t_hi, t_lo));
    exit[a] = hn::IfThenElse(parallel, hn::Set(d, slab.parallel_exit[a]),
                             hn::IfThenElse(negative, t_lo, t_hi));
  }
  t_in = hn::Max(enter[0], hn::Max(enter[1], hn::Max(enter[2], hn::Zero(d))));
  t_out = hn::Min(exit[0], hn::Min(exit[1], exit[2]));
}

// The classification table of shadow_interval.h for one block.
HWY_INLINE void Classify(DF d, const ShadowConfig& config, VF t_in, VF t_out, const float* depth,
                         const float* range_factor, float* t_near, float* t_far, float* near_depth,
                         std::uint8_t* cls) {
  const auto inf = hn::Set(d, std::numeric_limits<float>::infinity());
  const auto dv = hn::LoadU(d, depth);
  const auto valid = hn::And(
      hn::And(hn::Gt(dv, hn::Zero(d)), hn::Lt(dv, inf)),
      hn::And(hn::Ge(dv, hn::Set(d, config.min_range)), hn::Le(dv, hn::Set(d, config.max_range))));
  const auto factor = hn::LoadU(d, range_factor);
  const auto r = hn::Mul(dv, factor);
  const auto margin = hn::Add(hn::Set(d, config.noise_margin), hn::Mul(hn::Set(d, config.noise_margin_per_m), r));
  const auto s = hn::Sub(r, margin);
  const auto hit = hn::Le(t_in, t_out);
  const auto unknown = config.invalid_is_empty ? hn::Lt(inf, inf) : hn::Not(valid);
  const auto hidden = hn::And(hit, hn::Or(unknown, hn::And(valid, hn::Le(s, t_in))));
  const auto surface = hn::And(hn::And(hit, valid), hn::And(hn::Gt(s, t_in), hn::Lt(s, t_out)));
  hn::StoreU(hn::IfThenElse(hidden, t_in, hn::IfThenElse(surface, s, inf)), d, t_near);
  hn::StoreU(hn::IfThenElse(hn::Or(hidden, surface), t_out, hn::Neg(inf)), d, t_far);
  const auto near = hn::Mul(hn::Set(d, config.near_keep), hn::Div(s, factor));
  hn::StoreU(hn::IfThenElse(hidden, hn::Zero(d), hn::IfThenElse(surface, near, inf)), d, near_depth);

  const hn::RebindToSigned<DF> di;
  const hn::Rebind<std::uint8_t, DF> du8;
  const auto cls_i = hn::IfThenElse(
      hn::RebindMask(di, hidden), hn::Set(di, static_cast<std::int32_t>(PixelClass::kHidden)),
      hn::IfThenElseZero(hn::RebindMask(di, surface),
                         hn::Set(di, static_cast<std::int32_t>(PixelClass::kSurface))));
  hn::StoreU(hn::DemoteTo(du8, cls_i), du8, cls);
}

void ClipRays(const detail::SlabSetup& slab, const float* dx, const float* dy, const float* dz,
              std::size_t n, float* t_in, float* t_out) {
  const DF d;
  const auto inf = hn::Set(d, std::numeric_limits<float>::infinity());
  ForEachBlock<3, 2>(d, n, {dx, dy, dz}, {t_in, t_out}, nullptr,
                     [&](const auto& in, const auto& out, std::uint8_t*) {
                       VF lo, hi;
                       ClipToBox(d, slab, in[0], in[1], in[2], lo, hi);
                       const auto hit = hn::Le(lo, hi);
                       hn::StoreU(hn::IfThenElse(hit, lo, inf), d, out[0]);
                       hn::StoreU(hn::IfThenElse(hit, hi, hn::Neg(inf)), d, out[1]);
                     });
}

void ClassifyClipped(const ShadowConfig& config, const float* t_in, const float* t_out,
                     const float* range_factor, const float* depth, std::size_t n, float* t_near,
                     float* t_far, float* near_depth, std::uint8_t* cls) {
  const DF d;
  ForEachBlock<4, 3>(d, n, {t_in, t_out, range_factor, depth}, {t_near, t_far, near_depth}, cls,
                     [&](const auto& in, const auto& out, std::uint8_t* c) {
                       Classify(d, config, hn::LoadU(d, in[0]), hn::LoadU(d, in[1]), in[3], in[2],
                                out[0], out[1], out[2], c);
                     });
}

void ShadowFused(const detail::SlabSetup& slab, const ShadowConfig& config, const float* dx,
                 const float* dy, const float* dz, const float* range_factor, const float* depth,
                 std::size_t n, float* t_near, float* t_far, float* near_depth, std::uint8_t* cls) {
  const DF d;
  ForEachBlock<5, 3>(d, n, {dx, dy, dz, range_factor, depth}, {t_near, t_far, near_depth}, cls,
                     [&](const auto& in, const auto& out, std::uint8_t* c) {
                       VF lo, hi;
                       ClipToBox(d, slab, in[0], in[1], in[2], lo, hi);
                       Classify(d, config, lo, hi, in[4], in[3], out[0], out[1], out[2], c);
                     });
}

void ClassifyNear(const float* near, std::size_t n, std::uint8_t* cls) {
  const DF d;
  const hn::RebindToSigned<DF> di;
  const hn::Rebind<std::uint8_t, DF> du8;
  const auto inf = hn::Set(d, std::numeric_limits<float>::infinity());
  ForEachBlock<1, 0>(d, n, {near}, {}, cls, [&](const auto& in, const auto&, std::uint8_t* c) {
    const auto v = hn::LoadU(d, in[0]);
    const auto hidden = hn::Eq(v, hn::Zero(d));
    const auto surface = hn::And(hn::Not(hidden), hn::Lt(v, inf));
    const auto cls_i = hn::IfThenElse(
        hn::RebindMask(di, hidden), hn::Set(di, static_cast<std::int32_t>(PixelClass::kHidden)),
        hn::IfThenElseZero(hn::RebindMask(di, surface), hn::Set(di, static_cast<std::int32_t>(PixelClass::kSurface))));
    hn::StoreU(hn::DemoteTo(du8, cls_i), du8, c);
  });
}

}  // namespace HWY_NAMESPACE
}  // namespace cellwatch
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cellwatch {

HWY_EXPORT(ClipRays);
HWY_EXPORT(ClassifyClipped);
HWY_EXPORT(ShadowFused);
HWY_EXPORT(ClassifyNear);

bool classify_near_depths(std::span<const float> near_depth, std::vector<std::uint8_t>& cls) {
  if (overlaps(near_depth, std::span<const std::uint8_t>(cls.data(), cls.capacity()))) return false;
  cls.resize(near_depth.size());
  HWY_DYNAMIC_DISPATCH(ClassifyNear)(near_depth.data(), near_depth.size(), cls.data());
  return true;
}

namespace detail {
namespace {

// Nearest float on the given side of v (box planes round outwards).
float round_towards(double v, bool down) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (!(std::fabs(v) <= std::numeric_limits<float>::max())) return v > 0 ? kInf : -kInf;
  const float f = static_cast<float>(v);
  if (down && f > v) return std::nextafter(f, -kInf);
  if (!down && f < v) return std::nextafter(f, kInf);
  return f;
}

}  // namespace

SlabSetup make_slab_setup(const Vec3& origin_W, const Aabb& box_W) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  SlabSetup slab{};
  const bool empty = box_W.empty();
  for (int a = 0; a < 3; ++a) {
    // An empty box: every plane at +-inf so that no ray enters (t_in = +inf > t_out = -inf).
    slab.lo[a] = empty ? kInf : round_towards(box_W.min[a] - origin_W[a], true);
    slab.hi[a] = empty ? -kInf : round_towards(box_W.max[a] - origin_W[a], false);
    const bool inside = !empty && box_W.min[a] <= origin_W[a] && origin_W[a] <= box_W.max[a];
    slab.parallel_enter[a] = inside ? -kInf : kInf;
    slab.parallel_exit[a] = inside ? kInf : -kInf;
  }
  return slab;
}

namespace {
bool directions_fit(const PixelRays& rays, std::size_t n) {
  return rays.dx.size() == n && rays.dy.size() == n && rays.dz.size() == n;
}
}  // namespace

bool prepare_clip(const PixelRays& rays, RayBoxClip& out) {
  const std::size_t n = rays.dx.size();
  if (!directions_fit(rays, n)) return false;
  out.t_in.resize(n);
  out.t_out.resize(n);
  return true;
}

bool prepare_shadow(std::span<const float> range_factor, std::span<const float> depth,
                    std::size_t pixels, ShadowIntervals& out) {
  if (range_factor.size() != pixels || depth.size() != pixels) return false;
  size_shadow(pixels, out);
  return true;
}

void size_shadow(std::size_t pixels, ShadowIntervals& out) {
  out.t_near.resize(pixels);
  out.t_far.resize(pixels);
  out.near_depth.resize(pixels);
  out.cls.resize(pixels);
}

bool prepare_shadow(const PixelRays& rays, std::span<const float> depth, ShadowIntervals& out) {
  return directions_fit(rays, depth.size()) &&
         prepare_shadow(rays.range_factor, depth, depth.size(), out);
}

}  // namespace detail

bool clip_rays_to_box(const PixelRays& rays, const Vec3& origin_W, const Aabb& box_W,
                      RayBoxClip& out) {
  if (!detail::prepare_clip(rays, out)) return false;
  HWY_DYNAMIC_DISPATCH(ClipRays)(detail::make_slab_setup(origin_W, box_W), rays.dx.data(),
                                 rays.dy.data(), rays.dz.data(), rays.dx.size(), out.t_in.data(),
                                 out.t_out.data());
  return true;
}

bool shadow_intervals(const RayBoxClip& clip, std::span<const float> range_factor,
                      std::span<const float> depth, const ShadowConfig& config,
                      ShadowIntervals& out) {
  const std::size_t n = clip.t_in.size();
  if (clip.t_out.size() != n || !detail::prepare_shadow(range_factor, depth, n, out)) return false;
  HWY_DYNAMIC_DISPATCH(ClassifyClipped)(config, clip.t_in.data(), clip.t_out.data(),
                                        range_factor.data(), depth.data(), n, out.t_near.data(),
                                        out.t_far.data(), out.near_depth.data(), out.cls.data());
  return true;
}

bool shadow_intervals(const RayBoxClip& clip, std::span<const float> range_factor, int width,
                      const ImageWindow& win, std::span<const float> depth, const ShadowConfig& config,
                      ShadowIntervals& out) {
  const std::size_t n = clip.t_in.size();
  const ImageShape ws = win.shape();
  const bool inside = width > 0 && n % static_cast<std::size_t>(width) == 0 && win.x0 >= 0 && win.y0 >= 0 &&
                      !win.empty() && win.x1 <= width &&
                      static_cast<std::size_t>(win.y1) <= n / static_cast<std::size_t>(width);
  if (!inside || clip.t_out.size() != n || range_factor.size() != n) return false;
  if (depth.size() != ws.pixels()) return false;
  detail::size_shadow(ws.pixels(), out);
  const std::size_t rw = static_cast<std::size_t>(ws.width);
  for (int v = 0; v < ws.height; ++v) {
    const std::size_t from = static_cast<std::size_t>(win.y0 + v) * static_cast<std::size_t>(width) +
                             static_cast<std::size_t>(win.x0);
    const std::size_t to = static_cast<std::size_t>(v) * rw;
    HWY_DYNAMIC_DISPATCH(ClassifyClipped)(config, clip.t_in.data() + from, clip.t_out.data() + from,
                                          range_factor.data() + from, depth.data() + to, rw,
                                          out.t_near.data() + to, out.t_far.data() + to,
                                          out.near_depth.data() + to, out.cls.data() + to);
  }
  return true;
}

bool shadow_intervals(const PixelRays& rays, const Vec3& origin_W, const Aabb& box_W,
                      std::span<const float> depth, const ShadowConfig& config,
                      ShadowIntervals& out) {
  if (!detail::prepare_shadow(rays, depth, out)) return false;
  HWY_DYNAMIC_DISPATCH(ShadowFused)(detail::make_slab_setup(origin_W, box_W), config,
                                    rays.dx.data(), rays.dy.data(), rays.dz.data(),
                                    rays.range_factor.data(), depth.data(), depth.size(),
                                    out.t_near.data(), out.t_far.data(), out.near_depth.data(),
                                    out.cls.data());
  return true;
}

}  // namespace cellwatch
#endif  // HWY_ONCE
