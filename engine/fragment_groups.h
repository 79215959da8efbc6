// Fragment control after fusion (README "Fusion at scale"). Most fused objects of a cell with many
// sensors are pieces of one unknown object standing on or beside a known body: the sensors that see
// the object give it the same unknown segments, and only the known fragments chosen from the other
// sensors (where the object is inside a known body's shadow) differ. Such a group — same unknown
// member in every sensor where any member is unknown — is replaced by one convex superset: the
// intersection of S with those unknown hulls, clipped to the box around the group's pieces. It
// contains every piece (conservative) and lies in the object's own shadows, but it also fills the
// gaps between the pieces (space a known-fragment sensor may see as free), so a group needs at
// least Config::min_unknown unknown members. Pieces the known space
// explains (the robot itself) stay apart, so the robot is still recognised; all-known tuples and
// covers pass unchanged.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "engine/fused_object.h"
#include "engine/known_space.h"
#include "engine/shadow_hull.h"
#include "engine/work_budget.h"
#include "kernels/intersect.h"
#include "kernels/reusable_list.h"

namespace cellwatch {

class FragmentGroups {
 public:
  struct Config {
    bool merge = true;
    // Unknown members a group needs: its superset is bounded by that many of the object's own
    // shadows. With one, a group is a single sensor's shadow cut to a box — measured on the paper
    // cell (two sensors): 17 more collision cycles of 1500.
    int min_unknown = 2;
  };
  explicit FragmentGroups(const Config& config) : config_(config) {}

  // Replaces each group of two or more pieces in `objects` by its superset (FusedObject::group;
  // its tuple keeps the unknown members, -1 elsewhere). Returns the pieces merged away.
  // With `work` (the cycle's budget): each piece's containment test is charged its convex
  // differences (out of budget: not explained, so merged — a superset either way), and a group's
  // superset one clip per bound (the box and each unknown member); a group that cannot be paid
  // for is not formed — its pieces stay as they are (exact) — and counted as a fallback.
  // The budget's decisions are taken in order on this thread, then the supersets (the cost: their
  // clips) are built in parallel on the caller's TBB arena: the result does not depend on the
  // threads.
  int merge(std::span<const std::span<const ShadowHull>> hulls, const ConvexPolytope& space,
            ReusableList<FusedObject>& objects, KnownSpace* known, WorkBudget* work = nullptr);

 private:
  bool groupable(std::span<const std::span<const ShadowHull>> hulls, const FusedObject& o) const;

  // A group the budget pays for: its pieces order_[begin, end), the first not explained, their box.
  struct Formed {
    size_t begin, end;
    int first;
    Aabb box;
    bool nonempty = false;  // its superset
  };
  struct Scratch {  // one per chunk of the parallel supersets (engine/interleaved_chunks.h)
    PolytopeClipper clipper;
    ConvexPolytope acc, next;
  };

  Config config_;
  std::vector<int> order_;                // groupable objects, sorted by key
  std::vector<unsigned char> drop_;       // per object: merged into another
  std::vector<unsigned char> explained_;  // per object of a group: the known space explains it
  std::vector<std::vector<int>> key_;     // per object: unknown members, -1 for known ones
  std::vector<Formed> formed_;
  std::vector<std::unique_ptr<Scratch>> scratch_;
};

}  // namespace cellwatch
