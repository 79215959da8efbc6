// Step A4: intersect shadow hulls over sensors. Depth-first over sensors (fewest hulls first):
// a hull joins a partial tuple only when its bounding box meets the partial intersection's, and
// the exact convex intersection is taken at every level so that empty tuples die early.
#pragma once

#include <span>

#include "engine/fused_object.h"
#include "engine/shadow_hull.h"
#include "kernels/intersect.h"
#include "kernels/reusable_list.h"

namespace cellwatch {

class Fusion {
 public:
  struct Config {
    // Bounded latency: a cycle producing more fused objects than this is unsafe (overflow).
    int max_objects = 4096;
  };
  enum class Status { ok, overflow };

  explicit Fusion(const Config& config) : config_(config) {}

  // hulls[i] lists sensor i's hulls; `space` is the surveilled space S (every result is clipped
  // to it). Replaces `out`'s content.
  Status fuse(std::span<const std::span<const ShadowHull>> hulls, const ConvexPolytope& space,
              ReusableList<FusedObject>& out);

 private:
  bool descend(int level, ReusableList<FusedObject>& out);

  Config config_;
  PolytopeClipper clipper_;
  std::span<const std::span<const ShadowHull>> hulls_;
  std::vector<int> order_;             // sensors by ascending hull count
  std::vector<int> chosen_;            // chosen_[sensor] = hull index on the current path
  std::vector<ConvexPolytope> level_;  // level_[k] = intersection of the first k+1 chosen hulls
  const ConvexPolytope* space_ = nullptr;
};

}  // namespace cellwatch
