#include "engine/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/convex_hull.h"
#include "kernels/distance.h"
#include "robot/link_geometry.h"

namespace cellwatch {

namespace {

// A point or a segment as a polytope, thickened by 1e-9 m (far below every tolerance).
ConvexPolytope thin_box(const Pose& X, const Vec3& size) {
  return ConvexPolytope::box(X, cwise_max(size, Vec3{2e-9, 2e-9, 2e-9}));
}

}  // namespace

double distance_lower_bound(const ConvexPolytope& p, const PlacedShape& s) {
  ConvexPolytope core;
  double radius = 0;
  switch (s.shape.type) {
    case ShapeType::box:
      core = ConvexPolytope::box(s.X_WP, s.shape.size);
      break;
    case ShapeType::sphere:
      core = thin_box(s.X_WP, {});
      radius = s.shape.radius;
      break;
    case ShapeType::capsule:
      core = thin_box(s.X_WP, {0, 0, s.shape.length});
      radius = s.shape.radius;
      break;
    case ShapeType::cylinder:
    case ShapeType::mesh: {
      std::vector<Vec3> points;
      append_conservative_points(s.shape, s.X_WP, points);
      if (convex_hull(points, core) == HullStatus::failed) return -1;
      break;
    }
  }
  if (!p.bounds().inflated(radius).intersects(core.bounds())) {
    // Far apart: the box distance is a valid lower bound and saves a GJK call.
    const double gap = p.bounds().distance(core.bounds()) - radius;
    if (gap > 0) return gap;
  }
  const DistanceResult d = distance(p, core);
  if (d.status == DistanceStatus::failed) return -1;
  return std::max(0.0, d.distance - radius - 2e-9);
}

GroundTruth::GroundTruth(const CellScenario& cell, const RobotConfig* robot, std::span<const KnownObject> known,
                         const ConvexPolytope& space)
    : cell_(cell), robot_(robot), space_(space) {
  for (const KnownObject& k : known) known_.push_back(k.name);
}

void GroundTruth::set_time(double t, std::span<const double> q) {
  objects_.clear();
  counts_.clear();
  std::vector<Vec3> points;
  for (const SceneObject& o : cell_.objects) {
    const bool known = std::find(known_.begin(), known_.end(), o.name()) != known_.end();
    for (const PlacedShape& s : o.primitives(t)) {
      objects_.push_back(s);
      points.clear();
      append_conservative_points(s.shape, s.X_WP, points);
      bool inside = !known;
      for (const Vec3& p : points) inside = inside && space_.contains(p);
      counts_.push_back(inside);
    }
  }
  robot_parts_.clear();
  if (!robot_) return;
  const RobotModel& m = *robot_->model;
  X_WL_.resize(m.link_count());
  m.link_poses(q, robot_->X_WB, X_WL_);
  for (int l = 0; l < m.link_count(); ++l)
    for (const CollisionShape& c : m.link(l).shapes) robot_parts_.push_back({c.shape, X_WL_[l] * c.X_LS});
}

void GroundTruth::classify(std::span<const FusedObject> objects, std::vector<Kind>& out) const {
  out.assign(objects.size(), Kind::pseudo);
  for (size_t j = 0; j < objects.size(); ++j) {
    const ConvexPolytope& p = objects[j].polytope;
    for (const PlacedShape& s : objects_) {
      if (distance_lower_bound(p, s) == 0) {
        out[j] = Kind::object;
        break;
      }
    }
    if (out[j] != Kind::pseudo) continue;
    for (const PlacedShape& s : robot_parts_) {
      if (distance_lower_bound(p, s) == 0) {
        out[j] = Kind::robot;
        break;
      }
    }
  }
}

double GroundTruth::object_distance(std::span<const ConvexPolytope> zones) const {
  double best = std::numeric_limits<double>::infinity();
  for (const ConvexPolytope& z : zones)
    for (size_t k = 0; k < objects_.size(); ++k) {
      if (!counts_[k]) continue;
      const double d = distance_lower_bound(z, objects_[k]);
      if (d >= 0) best = std::min(best, d);
    }
  return best;
}

}  // namespace cellwatch
