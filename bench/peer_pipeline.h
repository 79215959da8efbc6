// The peer: what an integrator builds today with MoveIt's occupancy map monitor, from the real
// libraries (liboctomap, libfcl), for side-by-side runs with cellwatch on identical frames.
// Per cycle and sensor, as MoveIt's point cloud octomap updater does it:
//   1. self filter: the robot (and the static known objects) rendered into the same virtual depth
//      image cellwatch uses, padded by the sensor's known margin (laterally and towards the
//      sensor, as MoveIt's mesh filter pads the model); a pixel at or behind the padded model is
//      the robot's or in its shadow and is removed (its ray still frees space, as MoveIt clears
//      the rays to the robot's own points);
//   2. the time-of-flight veil and speckle filters (a pixel between a nearer and a farther
//      neighbour is a flying pixel, a pixel with no neighbour within the jump an outlier: no
//      reading), then back-projection of the other valid pixels to a point cloud in the world frame;
//   3. OcTree::insertPointCloud(cloud, sensor origin, max range): ray casting that frees the cells
//      up to every point and marks the point's cell hit (log-odds, clamped). Points outside the
//      crop box (the clip box: floor and fences are not the cell's business) and the robot's own
//      points only free their ray's part inside the box (a crop filter that keeps the clearing).
//      Updates are lazy with one updateInnerOccupancy per cycle, and rays are cast once per end
//      cell (insertPointCloud's discretize): OctoMap's fast paths.
// Then FCL distance from every safety zone (the same inflated link hulls at the same
// configurations, as fcl::Convex, built once in the link frame and posed per cycle) to an
// fcl::OcTree of the map: occupied = log-odds at or above the tree's occupancy threshold; unknown
// space is free, as MoveIt treats it. The map persists over cycles, like MoveIt's.
// OctoMap, FCL and Eigen stay inside peer_pipeline.cpp.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "engine/engine.h"
#include "kernels/aabb.h"

namespace cellwatch {

class PeerPipeline {
 public:
  struct Config {
    double resolution = 0.02;  // m, the OctoMap's leaf size
    double max_range = 0;      // m, insertPointCloud's max range; 0: each sensor's max range
    Aabb crop;                 // points outside mark nothing (empty box: no crop)
    float veil_jump = 0.1f;    // m: the veil and speckle filters' depth jump; 0: off
  };

  struct Result {
    double min_distance = 0;  // m from the zones to the occupied cells; 0: contact; +inf: none
    int closest_zone = -1;    // zone index, configuration-major as SafetyZoneGenerator::generate
    bool collision = false;   // some zone meets an occupied cell
    double filter_ms = 0, insert_ms = 0, distance_ms = 0;  // per stage of the last cycle
  };

  // Takes the sensors, the robot (model, base, safety margin, static link zones), the known
  // objects and the known margins from `engine` (what cellwatch is configured with). Throws
  // ConfigError for a config cellwatch's Engine would reject the same way (no robot, bad sizes).
  PeerPipeline(Config config, const EngineConfig& engine);
  ~PeerPipeline();
  PeerPipeline(const PeerPipeline&) = delete;
  PeerPipeline& operator=(const PeerPipeline&) = delete;

  // One cycle on the same input as Engine::process (frames, q_now, lookahead).
  const Result& process(const CycleInput& input);

  // The zones of the last cycle in the world frame (for checks against ground truth).
  std::span<const ConvexPolytope> zones() const;
  // Occupied leaves of the map now (walks the whole tree: not part of a cycle).
  long occupied_leaves() const;
  // Whether the map's leaf at p_W is occupied (unknown: false).
  bool occupied(const Vec3& p_W) const;
  const Config& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cellwatch
