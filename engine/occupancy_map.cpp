#include "engine/occupancy_map.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "sensors/config_error.h"

namespace cellwatch {

OccupancyMapStats write_occupancy_map(std::span<const Sensor> sensors, std::span<const DepthImage> depth,
                                      const Aabb& bounds, double resolution, const std::string& path) {
  octomap::OcTree tree(resolution);
  octomap::point3d lo(bounds.min.x, bounds.min.y, bounds.min.z), hi(bounds.max.x, bounds.max.y, bounds.max.z);
  tree.setBBXMin(lo);
  tree.setBBXMax(hi);
  tree.useBBXLimit(true);
  for (size_t i = 0; i < sensors.size() && i < depth.size(); ++i) {
    const Sensor& s = sensors[i];
    octomap::Pointcloud cloud;
    for (int v = 0; v < s.height(); ++v)
      for (int u = 0; u < s.width(); ++u) {
        const float d = depth[i].at(u, v);
        if (!(d > 0) || !s.in_range(d)) continue;  // no return: nothing to carve
        const Vec3 p = s.point_W(u, v, d);
        cloud.push_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
      }
    const Vec3 o = s.origin_W();
    tree.insertPointCloud(cloud, octomap::point3d(o.x, o.y, o.z), -1, false, true);
  }
  tree.updateInnerOccupancy();
  OccupancyMapStats stats;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (tree.isNodeOccupied(*it)) ++stats.occupied_leaves;
    else ++stats.free_leaves;
  }
  // OctoMap reports progress on std::cout; keep the caller's output its own.
  std::ostringstream quiet;
  std::streambuf* const previous = std::cout.rdbuf(quiet.rdbuf());
  const bool written = tree.writeBinary(path);
  std::cout.rdbuf(previous);
  if (!written) throw ConfigError(path + ": cannot write the occupancy map");
  return stats;
}

}  // namespace cellwatch
