// The surveilled space S of the paper: the clip box intersected with every sensor's visible volume
// as far as pixel centres sample it (Sensor::sampled_frustum(): the aperture less the outer half
// of the border pixels' footprints; for radial sensors the frustum is a slight superset of the
// visible volume, see sensors/sensor.h, so S is too). The engine clips its per-sensor point sets to bounds(), the
// paper's "bounding box of S", and the fused objects to polytope().
#pragma once

#include <span>

#include "kernels/aabb.h"
#include "kernels/convex_polytope.h"
#include "sensors/sensor.h"

namespace cellwatch {

class SurveilledSpace {
 public:
  // Throws ConfigError when the clip box is empty or S is empty (or thinner than a film: volume
  // below 1e-9 m^3), naming the sensors whose frusta leave nothing in the clip box.
  SurveilledSpace(std::span<const Sensor> sensors, const Aabb& clip_box);

  const ConvexPolytope& polytope() const { return polytope_; }
  const Aabb& bounds() const { return polytope_.bounds(); }
  const Aabb& clip_box() const { return clip_box_; }
  double volume() const { return polytope_.volume(); }
  bool contains(const Vec3& p_W, double tolerance = 0) const { return polytope_.contains(p_W, tolerance); }

 private:
  Aabb clip_box_;
  ConvexPolytope polytope_;
};

}  // namespace cellwatch
