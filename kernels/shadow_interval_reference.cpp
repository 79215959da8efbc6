// Scalar references for kernels/shadow_interval.h: one pixel at a time, the float operations of
// the SIMD kernels in the same order.
#include <cmath>

#include "kernels/image_shape.h"
#include "kernels/shadow_interval.h"

namespace cellwatch::reference {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Ties return b, as SIMD max/min instructions do (this decides the sign of a zero result).
float max2(float a, float b) { return a > b ? a : b; }
float min2(float a, float b) { return a < b ? a : b; }

struct Clip {
  float t_in, t_out;
  bool hit() const { return t_in <= t_out; }
};

Clip clip_ray(const detail::SlabSetup& slab, float dx, float dy, float dz) {
  const float dir[3] = {dx, dy, dz};
  float enter[3];
  float exit[3];
  for (int a = 0; a < 3; ++a) {
    const float inv = 1.0f / dir[a];
    if (std::fabs(inv) == kInf) {  // parallel to this slab (see the header)
      enter[a] = slab.parallel_enter[a];
      exit[a] = slab.parallel_exit[a];
      continue;
    }
    const float t_lo = slab.lo[a] * inv;
    const float t_hi = slab.hi[a] * inv;
    enter[a] = inv < 0 ? t_hi : t_lo;
    exit[a] = inv < 0 ? t_lo : t_hi;
  }
  return {max2(enter[0], max2(enter[1], max2(enter[2], 0.0f))),
          min2(exit[0], min2(exit[1], exit[2]))};
}

}  // namespace

bool classify_near_depths(std::span<const float> near_depth, std::vector<std::uint8_t>& cls) {
  if (overlaps(near_depth, std::span<const std::uint8_t>(cls.data(), cls.capacity()))) return false;
  cls.resize(near_depth.size());
  for (std::size_t i = 0; i < near_depth.size(); ++i) {
    const float v = near_depth[i];
    cls[i] = static_cast<std::uint8_t>(v == 0 ? PixelClass::kHidden : v < kInf ? PixelClass::kSurface : PixelClass::kEmpty);
  }
  return true;
}

bool clip_rays_to_box(const PixelRays& rays, const Vec3& origin_W, const Aabb& box_W,
                      RayBoxClip& out) {
  if (!detail::prepare_clip(rays, out)) return false;
  const detail::SlabSetup slab = detail::make_slab_setup(origin_W, box_W);
  for (std::size_t i = 0; i < rays.dx.size(); ++i) {
    const Clip c = clip_ray(slab, rays.dx[i], rays.dy[i], rays.dz[i]);
    out.t_in[i] = c.hit() ? c.t_in : kInf;
    out.t_out[i] = c.hit() ? c.t_out : -kInf;
  }
  return true;
}

bool shadow_intervals(const PixelRays& rays, const Vec3& origin_W, const Aabb& box_W,
                      std::span<const float> depth, const ShadowConfig& config,
                      ShadowIntervals& out) {
  if (!detail::prepare_shadow(rays, depth, out)) return false;
  const std::size_t n = depth.size();
  const detail::SlabSetup slab = detail::make_slab_setup(origin_W, box_W);
  for (std::size_t i = 0; i < n; ++i) {
    const Clip c = clip_ray(slab, rays.dx[i], rays.dy[i], rays.dz[i]);
    const float d = depth[i];
    const bool valid = std::isfinite(d) && d > 0 && d >= config.min_range && d <= config.max_range;
    const float r = d * rays.range_factor[i];
    const float margin = config.noise_margin + config.noise_margin_per_m * r;
    const float s = r - margin;
    PixelClass cls = PixelClass::kEmpty;
    if (!c.hit()) {
      cls = PixelClass::kEmpty;
    } else if (!valid) {
      cls = config.invalid_is_empty ? PixelClass::kEmpty : PixelClass::kHidden;
    } else if (s <= c.t_in) {
      cls = PixelClass::kHidden;
    } else if (s < c.t_out) {
      cls = PixelClass::kSurface;
    }
    out.cls[i] = static_cast<std::uint8_t>(cls);
    out.t_near[i] = cls == PixelClass::kHidden ? c.t_in : cls == PixelClass::kSurface ? s : kInf;
    out.t_far[i] = cls == PixelClass::kEmpty ? -kInf : c.t_out;
    out.near_depth[i] = cls == PixelClass::kHidden    ? 0.0f
                        : cls == PixelClass::kSurface ? config.near_keep * (s / rays.range_factor[i])
                                                      : kInf;
  }
  return true;
}

}  // namespace cellwatch::reference
