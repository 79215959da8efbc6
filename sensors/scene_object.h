// Simulated unknown objects with ground truth: rigid shapes moving along waypoints, and walking
// persons. An object has one id (written to id images) and one or more rigid parts.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "kernels/aabb.h"
#include "kernels/pose.h"
#include "sensors/linear_motion.h"
#include "sensors/person.h"
#include "sensors/shape.h"

namespace cellwatch {

class SceneObject {
 public:
  // A rigid shape with constant orientation R_WO whose centre (the shape frame's origin) follows
  // `centre`.
  static SceneObject rigid(std::string name, int id, Shape shape, const Mat3& R_WO, LinearMotion centre);
  static SceneObject person(std::string name, int id, const PersonConfig& config);

  const std::string& name() const { return name_; }
  int id() const { return id_; }
  bool is_person() const { return person_ != nullptr; }
  int part_count() const { return static_cast<int>(shapes_.size()); }
  const Shape& part_shape(int i) const { return shapes_[static_cast<size_t>(i)]; }
  // World poses of the parts at time t (out resized to part_count(); capacity reused).
  void part_poses(double t, std::vector<Pose>& out) const;

  // Ground truth at time t (for tests and analysis; these allocate).
  std::vector<PlacedShape> primitives(double t) const;
  // The solid is the union of the parts. Outside it, signed_distance is the exact Euclidean
  // distance; inside it is negative (the depth inside the deepest part).
  double signed_distance(const Vec3& p_W, double t) const;
  bool contains(const Vec3& p_W, double t) const { return signed_distance(p_W, t) <= 0; }
  Aabb bounds(double t) const;
  // Appends n points uniformly distributed in the union of the parts (overlaps counted once); fewer
  // only for a zero-volume mesh.
  void sample_interior(std::mt19937_64& rng, int n, double t, std::vector<Vec3>& out_W) const;

  // Rigid objects: the orientation and centre motion.
  const Mat3& R_WO() const { return R_WO_; }
  const LinearMotion& centre_motion() const { return centre_; }

 private:
  std::string name_;
  int id_ = 0;
  std::vector<Shape> shapes_;
  Mat3 R_WO_;
  LinearMotion centre_;
  std::shared_ptr<const PersonModel> person_;
};

}  // namespace cellwatch
