#include "sensors/simulated_world.h"

#include <algorithm>

namespace cellwatch {

SimulatedWorld::SimulatedWorld(std::vector<SceneObject> objects) : objects_(std::move(objects)) {
  for (const SceneObject& o : objects_) {
    first_part_.push_back(scene_.part_count());
    for (int i = 0; i < o.part_count(); ++i) o.part_shape(i).add_to(scene_, o.id());
    first_free_id_ = std::max(first_free_id_, o.id() + 1);
  }
  set_time(0);
}

void SimulatedWorld::add_updater(PartUpdate update) { updaters_.push_back(std::move(update)); }

void SimulatedWorld::set_time(double t) {
  time_ = t;
  for (size_t k = 0; k < objects_.size(); ++k) {
    objects_[k].part_poses(t, poses_);
    for (size_t i = 0; i < poses_.size(); ++i) scene_.set_pose(first_part_[k] + static_cast<int>(i), poses_[i]);
  }
  for (const PartUpdate& u : updaters_) u(t, scene_);
  scene_.commit();
}

}  // namespace cellwatch
