// Fragment control before fusion (measured: README "Many sensors and fragmented objects"). A
// sensor's known-body pixels often fall apart into several real segments of one virtual segment
// (noise splits the match with the virtual image), and every fragment multiplies the tuples it
// takes part in — above all the mixed tuples of an unknown object standing on or next to a known
// body. Each real known segment lies within the virtual segment it is keyed by, so a group of
// fragments inside one virtual hull V can be replaced by V ∩ (the box around the group): a superset
// of every fragment (conservative) that still lies in V, so an all-known tuple still lies in the
// known space's K (the robot is still recognised). Unknown hulls pass unchanged.
#pragma once

#include <span>
#include <vector>

#include "engine/shadow_hull.h"
#include "kernels/intersect.h"
#include "kernels/reusable_list.h"

namespace cellwatch {

class KnownFragments {
 public:
  struct Config {
    bool merge = true;
    double tolerance = 1e-6;  // metres: a fragment vertex this close to V counts as inside
  };
  explicit KnownFragments(const Config& config) : config_(config) {}

  // One sensor: its real hulls and virtual (known) hulls → the hulls fusion takes (`out`), and per
  // entry of `out` the index of the real hull it stands for (the first of a merged group).
  void merge(std::span<const ShadowHull> real, std::span<const ShadowHull> known, ReusableList<ShadowHull>& out,
             std::vector<int>& source);

 private:
  Config config_;
  PolytopeClipper clipper_;
  std::vector<int> group_;  // per real hull: the virtual hull holding it, or -1
  std::vector<int> size_;   // per virtual hull: fragments in its group
  std::vector<int> entry_;  // per virtual hull: the entry of `out` its group went to, or -1
  std::vector<Aabb> box_;   // per virtual hull: around its group's fragments
};

}  // namespace cellwatch
