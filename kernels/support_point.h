// GJK's support mapping: the vertex of a point set that lies farthest along a direction, and how
// far. The distance routines (kernels/distance.h) ask it twice per GJK step for each of thousands
// of (zone, object) pairs per cycle, over every vertex. SIMD (runtime dispatch,
// kernels/simd_targets.h; the points are read as they are stored, three doubles each) with a
// scalar reference in namespace `reference`. Each point's value is dot(point, direction), i.e.
// (x ux + y uy) + z uz without fused multiply-add, so both give the same extent bit for bit and
// the same index (the first point at the extent). Points and direction must be finite.
#pragma once

#include <cstddef>
#include <span>

#include "kernels/vec3.h"

namespace cellwatch {

struct SupportPoint {
  std::size_t index = 0;  // the first point with dot(point, direction) == extent
  double extent = 0;      // the largest dot(point, direction)
};

// points must not be empty.
SupportPoint support_point(std::span<const Vec3> points, const Vec3& direction);

namespace reference {
SupportPoint support_point(std::span<const Vec3> points, const Vec3& direction);
}  // namespace reference

}  // namespace cellwatch
