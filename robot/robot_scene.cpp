#include "robot/robot_scene.h"

#include <algorithm>
#include <cmath>

namespace cellwatch {

RobotParts::RobotParts(const RobotModel& model, RaycastScene& scene, int id_offset)
    : model_(&model), id_offset_(id_offset), X_WL_(model.link_count()) {
  for (const int l : model.geometry_links())
    for (const CollisionShape& s : model.link(l).shapes) parts_.push_back({s.shape.add_to(scene, id_offset + l), l, s.X_LS});
}

bool RobotParts::set_configuration(RaycastScene& scene, std::span<const double> q, const Pose& X_WB) {
  if (static_cast<int>(q.size()) != model_->dof()) return false;
  if (!std::all_of(q.begin(), q.end(), [](double v) { return std::isfinite(v); })) return false;
  model_->link_poses(q, X_WB, X_WL_);
  bool ok = true;
  for (const Part& p : parts_) ok = scene.set_pose(p.part, X_WL_[p.link] * p.X_LS) && ok;
  return ok;
}

int RobotParts::link_of_id(int id) const {
  const int link = id - id_offset_;
  if (link < 0 || link >= model_->link_count() || !model_->link(link).has_geometry()) return -1;
  return link;
}

RobotScene::RobotScene(const RobotModel& model, const Pose& X_WB) : parts_(model, scene_, 0), X_WB_(X_WB) {
  scene_.commit();
}

bool RobotScene::set_configuration(std::span<const double> q) {
  if (!parts_.set_configuration(scene_, q, X_WB_)) return false;
  scene_.commit();
  posed_ = true;
  return true;
}

bool RobotScene::render(const Sensor& sensor, DepthImage& depth, IdImage& link_ids, double pull_margin,
                        RenderScratch* scratch) const {
  if (!posed_) {
    depth.resize(sensor.width(), sensor.height(), kInvalidDepth);
    link_ids.resize(sensor.width(), sensor.height(), kNoId);
    return false;
  }
  RenderOptions options;
  options.pull_towards_sensor = pull_margin;
  return scene_.render(sensor, depth, link_ids, options, scratch);
}

}  // namespace cellwatch
