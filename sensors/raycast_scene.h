// Ray casting of rigid parts into depth sensors: the one Embree wrapper of cellwatch. The simulator
// renders its scene objects with it, and robot/ renders the robot's links into virtual depth
// images. Embree stays behind the pimpl.
//
// A part is a rigid body with a caller-chosen int id (written to the id image). Each part's
// geometry sits in its own Embree scene in the part frame, built once; rendering traces each
// pixel's ray, transformed into the frame of every part whose projected bounds cover the pixel,
// and keeps the nearest hit. So moving a part (set_pose + commit) rebuilds nothing and allocates
// nothing (a top-level BVH over instances would be rebuilt, with allocations, on every commit).
// Analytic primitives (box, sphere, cylinder, capsule) are intersected exactly (double-precision
// ray intervals in Embree user geometry); meshes are Embree triangle geometry.
//
// Part frames P (all centred at the origin of P):
// - box(size): the box [-size/2, size/2].
// - sphere(radius).
// - cylinder(radius, height): axis z_P, z in [-height/2, height/2], flat caps.
// - capsule(radius, length): axis z_P; `length` is the length of the cylindrical part, i.e. the
//   distance between the two hemisphere centres at z = +-length/2 (Drake/FCL/Bullet convention);
//   the capsule reaches from z = -(length/2 + radius) to +(length/2 + radius). length 0 = sphere.
//
// Threading: add_*, set_pose, set_enabled and commit must not run concurrently with anything else;
// after commit(), render() may be called concurrently from several threads (for different output
// images and scratch). Allocation: set_pose() and commit() allocate nothing once warmed up, nor
// does render() with a caller's RenderScratch once that has served a render; without one it uses
// its thread's own, so a thread's first renders allocate (a per-cycle caller on a thread pool,
// whose tasks may land on a thread that has not rendered yet, passes its own).
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "kernels/aabb.h"
#include "kernels/pose.h"
#include "kernels/vec3.h"
#include "sensors/image.h"
#include "sensors/sensor.h"

namespace cellwatch {

struct RenderOptions {
  // Metres subtracted from the range along every ray that hits (clamped at 0), applied after the
  // hit has been found valid; for known volumes (known_margin) that must reach towards the sensor.
  double pull_towards_sensor = 0;
  // Trace only pixels onto which some enabled part's world bounding box can project (a
  // conservative region: the result is identical to tracing every pixel). false traces every pixel.
  bool restrict_to_parts = true;
};

// The lists one render() builds (parts per image tile), kept between calls.
class RenderScratch {
 private:
  friend class RaycastScene;
  struct Rect {
    int part, tx0, ty0, tx1, ty1;
    float near;  // the part's nearest possible hit: the distance from the sensor to its box
  };
  std::vector<Rect> rects;
  std::vector<int> tile_begin, tile_parts;
  std::vector<float> part_near;
};

class RaycastScene {
 public:
  RaycastScene();
  ~RaycastScene();
  RaycastScene(RaycastScene&&) noexcept;
  RaycastScene& operator=(RaycastScene&&) noexcept;
  RaycastScene(const RaycastScene&) = delete;
  RaycastScene& operator=(const RaycastScene&) = delete;

  // Adding parts returns the part index (0, 1, ...), used by set_pose and set_enabled. New parts
  // are enabled and at the identity pose. Throws ConfigError for non-positive or non-finite
  // sizes, an empty mesh, non-finite vertices or out-of-range triangle indices.
  int add_mesh(std::span<const Vec3> vertices_P, std::span<const std::array<int, 3>> triangles, int id);
  int add_box(const Vec3& size, int id);
  int add_sphere(double radius, int id);
  int add_cylinder(double radius, double height, int id);
  int add_capsule(double radius, double length, int id);

  // Per-cycle updates, visible after commit(). Return false (and change nothing) for an unknown
  // part or a non-finite / non-rigid pose.
  bool set_pose(int part, const Pose& X_WP);
  bool set_enabled(int part, bool enabled);
  void commit();

  int part_count() const;
  int part_id(int part) const;
  const Pose& part_pose(int part) const;
  bool part_enabled(int part) const;
  // Tight bounds in the part frame, and the world box around them at the current pose.
  Aabb part_bounds_P(int part) const;
  Aabb part_bounds_W(int part) const;

  // Renders every enabled part into the sensor: depth in the sensor's convention (radial range or
  // planar z, metres), NaN where the first surface along the pixel-centre ray is missing or
  // outside [min_range, max_range] (an object nearer than min_range blocks the view: NaN, as on a
  // real sensor); ids = the hit part's id, kNoId exactly where depth is NaN. Resizes the images
  // (reusing their capacity: no allocation after warm-up). Returns false, with all pixels
  // invalid, when changes are pending (set_pose/set_enabled/add without commit).
  // With `scratch` null, the calling thread's own.
  bool render(const Sensor& sensor, DepthImage& depth, IdImage& ids, const RenderOptions& options = {},
              RenderScratch* scratch = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cellwatch
