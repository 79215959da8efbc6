// Step A4: intersect shadow hulls over sensors. Depth-first over sensors (fewest hulls first):
// a hull joins a partial tuple only when its bounding box meets the partial intersection's, and
// the exact convex intersection is taken at every level so that empty tuples die early. A tuple
// made only of known-body hulls lies in the known space's K by construction; once its partial
// intersection also lies near the known bodies, every all-known continuation is explained (the
// robot itself) and dropped: the robot's link-by-link tuples never multiply over sensors.
#pragma once

#include <span>

#include "engine/fused_object.h"
#include "engine/known_space.h"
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
  // to it). With `known`, explained known-body tuples are dropped (counted in pruned()); with
  // link_filter >= -1 only hulls of that link take part. Replaces `out`'s content.
  Status fuse(std::span<const std::span<const ShadowHull>> hulls, const ConvexPolytope& space,
              ReusableList<FusedObject>& out, KnownSpace* known = nullptr, int link_filter = kAllLinks);
  static constexpr int kAllLinks = -1000;
  // Partial tuples the last fuse() dropped as explained.
  int pruned() const { return pruned_; }

 private:
  // all_known: every hull so far is a known body's; near: and their intersection is near the bodies.
  bool descend(int level, bool all_known, bool near, ReusableList<FusedObject>& out);

  Config config_;
  PolytopeClipper clipper_;
  std::span<const std::span<const ShadowHull>> hulls_;
  std::vector<int> order_;             // sensors by ascending hull count
  std::vector<int> chosen_;            // chosen_[sensor] = hull index on the current path
  std::vector<ConvexPolytope> level_;  // level_[k] = intersection of the first k+1 chosen hulls
  const ConvexPolytope* space_ = nullptr;
  KnownSpace* known_ = nullptr;
  int link_filter_ = kAllLinks;
  int pruned_ = 0;
};

}  // namespace cellwatch
