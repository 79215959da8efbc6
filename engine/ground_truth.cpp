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

TruePart make_true_part(const PlacedShape& s) {
  TruePart part;
  switch (s.shape.type) {
    case ShapeType::box:
      part.core = ConvexPolytope::box(s.X_WP, s.shape.size);
      break;
    case ShapeType::sphere:
      part.core = thin_box(s.X_WP, {});
      part.radius = s.shape.radius;
      break;
    case ShapeType::capsule:
      part.core = thin_box(s.X_WP, {0, 0, s.shape.length});
      part.radius = s.shape.radius;
      break;
    case ShapeType::cylinder:
    case ShapeType::mesh: {
      std::vector<Vec3> points;
      append_conservative_points(s.shape, s.X_WP, points);
      if (convex_hull(points, part.core) == HullStatus::failed) part.core.clear();
      break;
    }
  }
  part.bounds = part.core.bounds().inflated(part.radius);
  return part;
}

double distance_lower_bound(const ConvexPolytope& p, const TruePart& part) {
  if (part.core.empty()) return -1;
  const DistanceResult d = distance(p, part.core);
  if (d.status == DistanceStatus::failed) return -1;
  return std::max(0.0, d.distance - part.radius - 2e-9);
}

double distance_lower_bound(const ConvexPolytope& p, const PlacedShape& s) {
  return distance_lower_bound(p, make_true_part(s));
}

GroundTruth::GroundTruth(const CellScenario& cell, const RobotConfig* robot, std::span<const KnownObject> known,
                         const ConvexPolytope& space)
    : cell_(cell), robot_(robot), space_(space) {
  for (const KnownObject& k : known) known_.push_back(k.name);
}

void GroundTruth::set_time(double t, std::span<const double> q) {
  std::vector<TrueObject> scene;
  for (const SceneObject& o : cell_.objects) scene.push_back({o.name(), o.primitives(t)});
  set_scene(scene, q);
}

void GroundTruth::set_scene(std::span<const TrueObject> objects, std::span<const double> q) {
  objects_.clear();
  counts_.clear();
  std::vector<Vec3> points;
  for (const TrueObject& o : objects) {
    const bool known = std::find(known_.begin(), known_.end(), o.name) != known_.end();
    for (const PlacedShape& s : o.parts) {
      objects_.push_back(make_true_part(s));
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
    for (const CollisionShape& c : m.link(l).shapes) robot_parts_.push_back(make_true_part({c.shape, X_WL_[l] * c.X_LS}));
}

void GroundTruth::classify(std::span<const FusedObject> objects, std::vector<Kind>& out) const {
  out.assign(objects.size(), Kind::pseudo);
  for (size_t j = 0; j < objects.size(); ++j) {
    const ConvexPolytope& p = objects[j].polytope;
    auto touches = [&](const TruePart& s) { return p.bounds().intersects(s.bounds) && distance_lower_bound(p, s) == 0; };
    for (const TruePart& s : objects_) {
      if (touches(s)) {
        out[j] = Kind::object;
        break;
      }
    }
    if (out[j] != Kind::pseudo) continue;
    for (const TruePart& s : robot_parts_) {
      if (touches(s)) {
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
