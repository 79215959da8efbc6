// The robot in Embree (through sensors/raycast_scene.h, the project's one Embree wrapper): one
// RaycastScene part per collision shape of every link with geometry, posed per configuration by
// instance-transform updates (microseconds, no BVH rebuild), rendered into any sensor's virtual
// depth image with the link per pixel. Parts are the exact collision geometry (meshes as
// triangles, URDF/DH primitives as exact primitives), not hulls, so the virtual image is as tight as
// the real robot; rays are cast only where parts can project (RaycastScene's restrict_to_parts).
#pragma once

#include <span>
#include <vector>

#include "kernels/pose.h"
#include "robot/robot_model.h"
#include "sensors/image.h"
#include "sensors/raycast_scene.h"
#include "sensors/sensor.h"

namespace cellwatch {

// The robot's parts inside a RaycastScene owned by someone else (e.g. the simulator's world, next
// to the scene objects). Part ids are id_offset + link index.
class RobotParts {
 public:
  // Adds the parts (at the identity pose; call set_configuration, then commit the scene). The
  // model must outlive this. Throws ConfigError when RaycastScene rejects a shape.
  RobotParts(const RobotModel& model, RaycastScene& scene, int id_offset = 0);

  // Sets every part's pose for joint values q with the base at X_WB; the caller commits the scene.
  // Returns false and changes nothing when q has the wrong size or a non-finite value. Never throws
  // or allocates.
  bool set_configuration(RaycastScene& scene, std::span<const double> q, const Pose& X_WB);

  const RobotModel& model() const { return *model_; }
  int id_offset() const { return id_offset_; }
  // The link an id image value belongs to, or -1 for ids that are not this robot's.
  int link_of_id(int id) const;
  int part_count() const { return static_cast<int>(parts_.size()); }

 private:
  struct Part {
    int part;  // RaycastScene part index
    int link;
    Pose X_LS;
  };
  const RobotModel* model_;
  int id_offset_;
  std::vector<Part> parts_;
  std::vector<Pose> X_WL_;  // scratch
};

// A RaycastScene holding the robot alone: the engine's source of virtual depth images (known
// volumes, paper step B). Id image values are link indices.
class RobotScene {
 public:
  explicit RobotScene(const RobotModel& model, const Pose& X_WB = Pose::identity());

  // Poses the links for q and commits (microseconds). Returns false and changes nothing for a wrong
  // size or non-finite q. Never throws or allocates.
  bool set_configuration(std::span<const double> q);
  // Moves the base; takes effect with the next set_configuration.
  void set_base(const Pose& X_WB) { X_WB_ = X_WB; }
  const Pose& base() const { return X_WB_; }

  // The virtual depth image of the robot in `sensor`'s depth convention: NaN where no link is seen
  // within the sensor's range, link_ids = link index where seen (kNoId elsewhere). Every valid range
  // is pulled towards the sensor by pull_margin metres (clamped at 0) so that measurements of the
  // real robot fall behind it. Allocation-free after warm-up; safe to call from several threads
  // for different images (and scratch: RaycastScene::render). Returns false (all pixels invalid)
  // before the first set_configuration.
  bool render(const Sensor& sensor, DepthImage& depth, IdImage& link_ids, double pull_margin = 0,
              RenderScratch* scratch = nullptr) const;

  const RobotModel& model() const { return parts_.model(); }
  // For adding further known objects (ids must not collide with link indices: use >= link_count()).
  RaycastScene& scene() { return scene_; }
  const RaycastScene& scene() const { return scene_; }

 private:
  RaycastScene scene_;
  RobotParts parts_;
  Pose X_WB_;
  bool posed_ = false;
};

}  // namespace cellwatch
