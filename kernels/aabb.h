// Axis-aligned bounding boxes. A default-constructed box is empty (min > max) and absorbs
// nothing in intersections; extend() grows it.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/vec3.h"

namespace cellwatch {

struct Aabb {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3 min{kInf, kInf, kInf};
  Vec3 max{-kInf, -kInf, -kInf};

  static Aabb from_min_max(const Vec3& lo, const Vec3& hi) { return {lo, hi}; }
  static Aabb from_center_size(const Vec3& c, const Vec3& size) {
    return {c - 0.5 * size, c + 0.5 * size};
  }

  bool empty() const { return !(min.x <= max.x && min.y <= max.y && min.z <= max.z); }
  Vec3 size() const { return empty() ? Vec3{} : max - min; }
  Vec3 center() const { return 0.5 * (min + max); }
  double volume() const {
    const Vec3 s = size();
    return s.x * s.y * s.z;
  }

  void extend(const Vec3& p) {
    min = cwise_min(min, p);
    max = cwise_max(max, p);
  }
  void extend(const Aabb& b) {
    if (b.empty()) return;
    extend(b.min);
    extend(b.max);
  }
  // Grows every side by `margin` (shrinks for negative margins).
  Aabb inflated(double margin) const {
    if (empty()) return *this;
    return {min - Vec3{margin, margin, margin}, max + Vec3{margin, margin, margin}};
  }

  // Half the box's width along the unit vector n: over the box, n . x lies within this of
  // n . center() (the clipper's and the known space's test whether a plane can cut what the box holds).
  double reach(const Vec3& n) const {
    const Vec3 half = 0.5 * size();
    return std::fabs(n.x) * half.x + std::fabs(n.y) * half.y + std::fabs(n.z) * half.z;
  }

  bool contains(const Vec3& p, double tolerance = 0) const {
    return p.x >= min.x - tolerance && p.x <= max.x + tolerance && p.y >= min.y - tolerance &&
           p.y <= max.y + tolerance && p.z >= min.z - tolerance && p.z <= max.z + tolerance;
  }
  // Closed boxes: touching counts as intersecting.
  bool intersects(const Aabb& b) const {
    return min.x <= b.max.x && b.min.x <= max.x && min.y <= b.max.y && b.min.y <= max.y &&
           min.z <= b.max.z && b.min.z <= max.z;
  }
  Aabb intersection(const Aabb& b) const { return {cwise_max(min, b.min), cwise_min(max, b.max)}; }

  // Euclidean distance between the two boxes (0 when they touch or overlap): a lower bound on the
  // distance between anything inside them.
  double distance(const Aabb& b) const {
    const Vec3 gap = cwise_max(cwise_max(b.min - max, min - b.max), Vec3{});
    return norm(gap);
  }

  friend bool operator==(const Aabb&, const Aabb&) = default;
};

}  // namespace cellwatch
