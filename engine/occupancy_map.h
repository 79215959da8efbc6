// The auxiliary OctoMap layer of DESIGN.md, for diagnostics only: one frame's depth images
// ray-cast into an occupancy octree (free space along every ray, occupied at its end) over a box,
// written as an OctoMap .bt file (view it with octovis). Space no ray reaches stays unknown — where
// pseudo-objects live. The convex obstacle set stays the authoritative, conservative answer;
// this map is neither (it marks measured surfaces, not what they hide). Offline cost: tens to
// hundreds of milliseconds per 160x120 image (DEPENDENCIES.md), not for the per-cycle path.
#pragma once

#include <span>
#include <string>

#include "kernels/aabb.h"
#include "sensors/image.h"
#include "sensors/sensor.h"

namespace cellwatch {

struct OccupancyMapStats {
  long occupied_leaves = 0;
  long free_leaves = 0;
};

// depth[i] belongs to sensors[i]. Throws ConfigError when the file cannot be written.
OccupancyMapStats write_occupancy_map(std::span<const Sensor> sensors, std::span<const DepthImage> depth,
                                      const Aabb& bounds, double resolution, const std::string& path);

}  // namespace cellwatch
