#include "sensors/scene_object.h"

#include <algorithm>

namespace cellwatch {

SceneObject SceneObject::rigid(std::string name, int id, Shape shape, const Mat3& R_WO, LinearMotion centre) {
  SceneObject o;
  o.name_ = std::move(name);
  o.id_ = id;
  o.shapes_ = {std::move(shape)};
  o.R_WO_ = R_WO;
  o.centre_ = std::move(centre);
  return o;
}

SceneObject SceneObject::person(std::string name, int id, const PersonConfig& config) {
  SceneObject o;
  o.name_ = std::move(name);
  o.id_ = id;
  o.person_ = std::make_shared<const PersonModel>(config);
  for (int i = 0; i < PersonModel::kPartCount; ++i) o.shapes_.push_back(o.person_->part_shape(i));
  return o;
}

void SceneObject::part_poses(double t, std::vector<Pose>& out) const {
  if (person_) {
    person_->part_poses(t, out);
    return;
  }
  out.resize(1);
  out[0] = Pose{R_WO_, centre_.position(t)};
}

std::vector<PlacedShape> SceneObject::primitives(double t) const {
  std::vector<Pose> poses;
  part_poses(t, poses);
  std::vector<PlacedShape> out;
  for (size_t i = 0; i < shapes_.size(); ++i) out.push_back({shapes_[i], poses[i]});
  return out;
}

double SceneObject::signed_distance(const Vec3& p_W, double t) const {
  double d = Aabb::kInf;
  for (const PlacedShape& s : primitives(t)) d = std::min(d, s.signed_distance(p_W));
  return d;
}

Aabb SceneObject::bounds(double t) const {
  Aabb b;
  for (const PlacedShape& s : primitives(t)) b.extend(s.bounds_W());
  return b;
}

void SceneObject::sample_interior(std::mt19937_64& rng, int n, double t, std::vector<Vec3>& out_W) const {
  const std::vector<PlacedShape> parts = primitives(t);
  std::vector<double> volumes;
  for (const PlacedShape& s : parts) volumes.push_back(s.shape.volume());
  std::discrete_distribution<int> pick(volumes.begin(), volumes.end());
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Vec3> one;
  // Volume-weighted part, uniform point in it, kept with probability 1 / (parts containing it):
  // uniform over the union.
  // (The attempt cap only matters for degenerate zero-volume meshes.)
  for (long found = 0, attempts = 0; found < n && attempts < 1000L * n + 1000; ++attempts) {
    const auto& part = parts[static_cast<size_t>(pick(rng))];
    one.clear();
    part.shape.sample_interior(rng, 1, one);
    if (one.empty()) continue;
    const Vec3 p = part.X_WP * one[0];
    int covering = 0;
    for (const PlacedShape& s : parts) covering += s.contains(p) ? 1 : 0;
    if (unit(rng) * std::max(covering, 1) < 1) {
      out_W.push_back(p);
      ++found;
    }
  }
}

}  // namespace cellwatch
