// A simulated workcell: scene objects rendered by Embree into any sensor. It knows nothing about
// robots: the caller adds more parts (the robot's links) to scene() with ids >= first_free_id()
// and poses them per time step through an updater, so one call attaches a robot:
//
//   world.add_updater([&](double t, RaycastScene& scene) { /* set_pose of the robot's parts at q(t) */ });
//
// Ids: object k (in the order given) has the id its SceneObject carries (the scenario loader uses
// 0, 1, ... in file order).
#pragma once

#include <functional>
#include <vector>

#include "sensors/image.h"
#include "sensors/raycast_scene.h"
#include "sensors/scene_object.h"
#include "sensors/sensor.h"

namespace cellwatch {

class SimulatedWorld {
 public:
  // Builds one RaycastScene part per object part, posed at time 0 (committed).
  explicit SimulatedWorld(std::vector<SceneObject> objects);

  const std::vector<SceneObject>& objects() const { return objects_; }
  RaycastScene& scene() { return scene_; }
  const RaycastScene& scene() const { return scene_; }
  // Smallest id above every object id (ids for parts the caller adds).
  int first_free_id() const { return first_free_id_; }

  using PartUpdate = std::function<void(double t, RaycastScene& scene)>;
  // Called by set_time, after the objects are posed and before the commit.
  void add_updater(PartUpdate update);

  // Poses every object (and runs the updaters) for time t, then commits the scene. Does not
  // allocate after warm-up; must not run concurrently with render().
  void set_time(double t);
  double time() const { return time_; }

  // Noise-free depth and ids at the current time (RaycastScene::render; safe to call concurrently
  // for different sensors).
  bool render(const Sensor& sensor, DepthImage& depth, IdImage& ids) const { return scene_.render(sensor, depth, ids); }

 private:
  std::vector<SceneObject> objects_;
  std::vector<int> first_part_;  // scene part index of each object's first part
  std::vector<PartUpdate> updaters_;
  RaycastScene scene_;
  std::vector<Pose> poses_;  // scratch
  int first_free_id_ = 0;
  double time_ = 0;
};

}  // namespace cellwatch
