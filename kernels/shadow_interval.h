// Per-pixel shadow intervals: which part of each pixel's ray inside the clip box may be occupied.
//
// A pixel's ray is p(t) = origin_W + t * dir_W (unit direction, so t is the range in metres).
// The slab method clips it to the clip box: [t_in, t_out], t_in >= 0 (a ray starting inside the box
// has t_in = 0); touching the box counts as a hit. The measured range is r = depth * range_factor
// (1 for radial sensors, 1/cos of the angle to the optical axis for planar ones), pulled towards
// the sensor by the noise margin, which grows with range like sensor noise does:
// s = r - (noise_margin + noise_margin_per_m * r). Then, for a ray that hits the box:
//   depth invalid (NaN, <= 0, inf, outside [min_range, max_range]) -> kHidden, [t_in, t_out]
//       (unknown: the whole in-box ray is occupied; invalid_is_empty makes it kEmpty, UNSAFE)
//   s <= t_in   (surface in front of the box, or at its entry) -> kHidden, [t_in, t_out]
//   s >= t_out  (the ray saw through the box)                  -> kEmpty
//   otherwise   (surface inside the box)                       -> kSurface, [s, t_out]
// and a ray that misses the box is kEmpty. Empty pixels have t_near = +inf, t_far = -inf (an
// empty interval, like an empty Aabb); the outputs never hold NaN. The same pass writes the
// interval's start as a depth value (the image's convention), pulled by a factor near_keep <= 1:
// near_depth = near_keep * (t_near / range_factor) for kSurface, 0 (the optical centre) for
// kHidden, +inf for kEmpty — what the shadow hulls are built from. Range limits apply to the depth
// value as stored in the image (z for planar sensors, range for radial ones).
//
// Axis-parallel rays: 1/dir = +-inf (also for |dir| below ~3e-39, whose slab crossing lies beyond
// 1e38 m) marks a ray parallel to that slab; it is inside the slab for every t when the origin is
// (closed interval), else never. Computing t from 0 * inf would give NaN; the kernels never do.
// Ray directions must be finite (the engine checks calibration at load time).
// The box is rounded outwards to float; everything per pixel is float math in a fixed order, so
// the SIMD kernels (runtime dispatch) and the scalar references in namespace `reference` agree bit
// for bit. Kernels return false, and do nothing, when the buffers' sizes differ; they never
// allocate once the outputs have the capacity for the image.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "kernels/aabb.h"
#include "kernels/image_window.h"
#include "kernels/vec3.h"

namespace cellwatch {

// Per-pixel class, also the value of the segmentation masks the engine builds from it.
enum class PixelClass : std::uint8_t { kEmpty = 0, kSurface = 1, kHidden = 2 };

// One ray per pixel, structure of arrays, all of the image's size.
struct PixelRays {
  std::span<const float> dx, dy, dz;    // unit direction, world frame
  std::span<const float> range_factor;  // range along the ray = depth * range_factor
};

// Per-pixel [t_in, t_out] of the ray inside the box; a miss is t_in = +inf, t_out = -inf. Rays and
// box are fixed for a static sensor, so the engine can compute this once instead of every cycle.
struct RayBoxClip {
  std::vector<float> t_in, t_out;
};

struct ShadowConfig {
  float noise_margin = 0;        // metres, >= 0
  float noise_margin_per_m = 0;  // metres per metre of range, in [0, 1)
  float min_range = 0;     // valid depth values, metres
  float max_range = std::numeric_limits<float>::infinity();
  // UNSAFE: invalid pixels become kEmpty instead of occupying their whole in-box ray. Only for
  // analysis of what dropouts cost; a safety configuration never sets it.
  bool invalid_is_empty = false;
  float near_keep = 1;  // in (0, 1]: see near_depth above
};

struct ShadowIntervals {
  std::vector<float> t_near, t_far;
  std::vector<float> near_depth;
  std::vector<std::uint8_t> cls;  // PixelClass values
};

bool clip_rays_to_box(const PixelRays& rays, const Vec3& origin_W, const Aabb& box_W,
                      RayBoxClip& out);

// Per cycle, from a precomputed clip (identical results to the fused overload below).
bool shadow_intervals(const RayBoxClip& clip, std::span<const float> range_factor,
                      std::span<const float> depth, const ShadowConfig& config,
                      ShadowIntervals& out);
// The same for the window `win` of an image `width` pixels wide: `clip` and `range_factor` are the
// full image's, read in place row by row (no copy of the static clip per cycle); `depth` and `out`
// are window-sized (compact, win.shape()). Pixel for pixel equal to the full-image call. False,
// doing nothing, when the window is not inside the image or a size differs.
bool shadow_intervals(const RayBoxClip& clip, std::span<const float> range_factor, int width,
                      const ImageWindow& win, std::span<const float> depth, const ShadowConfig& config,
                      ShadowIntervals& out);

// Clip and classify in one pass (for moving sensors, or to save the clip's memory traffic).
bool shadow_intervals(const PixelRays& rays, const Vec3& origin_W, const Aabb& box_W,
                      std::span<const float> depth, const ShadowConfig& config,
                      ShadowIntervals& out);

// The PixelClass of near depth values as the stage edits them (after speck removal and footprint
// dilation): 0 -> kHidden, finite -> kSurface, +inf (or NaN) -> kEmpty. Nonzero = in some segment,
// so the classes double as the labeller's mask.
bool classify_near_depths(std::span<const float> near_depth, std::vector<std::uint8_t>& cls);

namespace reference {
bool classify_near_depths(std::span<const float> near_depth, std::vector<std::uint8_t>& cls);
bool clip_rays_to_box(const PixelRays& rays, const Vec3& origin_W, const Aabb& box_W,
                      RayBoxClip& out);
bool shadow_intervals(const PixelRays& rays, const Vec3& origin_W, const Aabb& box_W,
                      std::span<const float> depth, const ShadowConfig& config,
                      ShadowIntervals& out);
}  // namespace reference

namespace detail {
// Per-axis constants of the slab test, shared by the SIMD and the reference kernels: box planes
// relative to the origin (rounded outwards to float), and the [enter, exit] of a parallel ray.
struct SlabSetup {
  float lo[3], hi[3];
  float parallel_enter[3], parallel_exit[3];
};
SlabSetup make_slab_setup(const Vec3& origin_W, const Aabb& box_W);

// Size checks and output sizing shared by the SIMD and the reference kernels.
bool prepare_clip(const PixelRays& rays, RayBoxClip& out);
bool prepare_shadow(std::span<const float> range_factor, std::span<const float> depth,
                    std::size_t pixels, ShadowIntervals& out);
bool prepare_shadow(const PixelRays& rays, std::span<const float> depth, ShadowIntervals& out);
void size_shadow(std::size_t pixels, ShadowIntervals& out);
}  // namespace detail

}  // namespace cellwatch
