// o_j of the paper: the intersection of one shadow hull from every sensor. Pseudo-objects (tuples
// whose hulls come from different real objects) are indistinguishable and kept: they are obstacles.
#pragma once

#include <vector>

#include "kernels/convex_polytope.h"

namespace cellwatch {

struct FusedObject {
  ConvexPolytope polytope;  // world frame, clipped to the surveilled space
  std::vector<int> tuple;   // provenance: tuple[i] = index, in sensor i's hull list, of the hull that made it
  bool all_known = false;   // every hull of the tuple came from known-object pixels (robot links, known objects)
  // Fusion's bounded-work fallback: the partial intersection over the sensors whose tuple entry
  // is >= 0, clipped to boxes around the other sensors' hulls (a superset of its completions).
  bool cover = false;
  // FragmentGroups: the superset of a group of pieces with the same unknown members (the tuple's
  // entries >= 0); -1 where the pieces had known members.
  bool group = false;
  // Fusion asked the known space, which does not wholly explain this object (a definite answer,
  // not a spent budget): later stages need not ask again.
  bool unexplained = false;
};

}  // namespace cellwatch
