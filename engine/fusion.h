// Step A4: intersect shadow hulls over sensors. Depth-first over sensors (order: below):
// a hull joins a partial tuple only when its bounding box meets the partial intersection's, and
// the exact convex intersection is taken at every level so that empty tuples die early. A tuple
// made only of known-body hulls lies in the known space's K by construction; once its partial
// intersection also lies near the known bodies, its all-known completions are explained (the
// robot itself) and dropped. Its completions through a real hull of a later sensor are not: that
// sensor may see an object the first ones see only as the robot (hidden behind it), so the
// partial tuple goes on while such a hull meets its box, unless the known space explains it as a
// whole (then every completion is explained and the subtree is dropped).
// The sensor order: the first two by ascending hull count (the parts below are pairs of them);
// after that, per partial tuple, the sensor with the fewest hulls whose boxes meet it (fail
// first: a sensor that sees its box as free ends it at once) — for an all-known partial tuple
// near the bodies, among the sensors with a real hull there (its all-known branches then run out
// of real hulls ahead, and end, soon).
//
// Bounded work for every input. Each clip operation (a partial tuple intersected with a hull, or
// with a box) costs one unit of Config::max_clips. A partial tuple whose continuations cannot be
// paid for — more candidate hulls at the next level than the units its subtree may spend — is not
// refined further: its partial intersection P (over the sensors so far) is a superset of every
// completion, so P, clipped to the bounding box of each remaining sensor's hulls that meet it, is
// emitted instead (a *cover*, FusedObject::cover). The result stays conservative, never
// overflows, and is exact (identical to full enumeration) whenever the budget suffices.
// A test whether the known space wholly explains a mixed partial tuple (KnownSpace::explains, itself
// bounded by its max_differences) costs one unit plus its convex differences; an explained one is
// dropped with its subtree. A complete mixed tuple gets one test, charged its convex differences
// (the collision check would test it anyway): explained, it is not emitted (it is the robot
// itself); not, it is emitted marked FusedObject::unexplained, so no later stage asks again; a test
// that ran out of budget leaves the question to the collision check. An all-known tuple's
// near-the-bodies test is charged its differences too (out of budget: "not near", conservative).
// With a WorkBudget (the cycle's, shared with the stages after fusion) fusion spends at most what
// the budget has left less Config::later_share of its limit, and pays what it spent.
// Budget split: a subtree may spend everything except a reserve of half a fair share for each
// sibling still to come (so one heavy region cannot starve the rest, but usually ends exact).
//
// Parts, on every thread of the arena. With two sensors or more the search is cut into parts, one
// per pair (a first-sensor hull's intersection with S, a second-sensor hull whose box meets it),
// run in parallel, each allowed what the first level left; their objects are concatenated in part
// order, the serial search's order. When together they need no more than that, the result is the
// whole search's, independent of the number of threads, and exact unless a subtree inside a part
// ran out of its allowance (rarer than in the serial search: each part is allowed the whole rest). When they need more (an overrun: where the parts stopped
// depends on the threads), none of their work is kept, it is charged as the whole rest of the
// budget, and each first-level intersection is emitted as a cover of its completions: bounded,
// conservative, coarse, and again independent of the threads. More parts than clips left: the
// serial search (with its finer covers).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "engine/fused_object.h"
#include "engine/known_space.h"
#include "engine/shadow_hull.h"
#include "engine/voxel_occupancy.h"
#include "engine/work_budget.h"
#include "kernels/intersect.h"
#include "kernels/reusable_list.h"

namespace cellwatch {

class Fusion {
 public:
  struct Config {
    // Clip operations per fuse() (>= 1). Every fused object costs at least one, except possibly
    // one cover of S itself, so fuse() returns at most max_clips + 1 objects.
    int max_clips = 20000;
    // With a shared WorkBudget: the share of its limit left for fragment groups and the distance
    // stage (fusion spends at most the budget's rest less this).
    double later_share = 0.1;
  };
  // What the last fuse() did. Per level l of the search (the l-th sensor in the search order):
  // partial tuples tried (exact intersections) and non-empty; after an overrun only the first level's.
  struct Stats {
    int clips = 0;             // clip operations spent (<= max_clips)
    int covers = 0;            // partial tuples emitted unrefined (the fallback)
    int known_covers = 0;      // of which all-known partial tuples (the robot may show as an obstacle)
    int pruned = 0;            // all-known tuples near the bodies dropped as explained: the last sensor's known
                               // hulls, and partial tuples with no real hull ahead
    int explained = 0;         // tuples dropped as wholly explained by the known space: mixed ones (partial or
                               // complete), all-known partial ones near the bodies; as a whole, or because
                               // every real hull ahead meets them inside its sensor's virtual hulls
    int voxel_pruned = 0;      // partial tuples dropped: no voxel marked by every sensor in their box
    int body_boxed = 0;        // all-known partial tuples dropped before or during their intersection
                               // (possibly empty): a grown body box holds their boxes' overlap, or the
                               // box of what a cut left of it, and no real hull ahead meets that box
    int parts = 0;             // independent parts the search ran in (0: the serial search)
    bool overrun = false;      // the parts needed more than the budget: the first level's covers
    std::vector<int> tried, survived;
    std::vector<int> order;    // sensors by ascending hull count (the first two levels; then per partial tuple)

    // The search's counters (covers to body_boxed, tried and survived for `sensors` levels) to zero,
    // and another search's added to them; clips, parts, overrun and order are fuse()'s own.
    void reset_counts(int sensors);
    void add_counts(const Stats& s);
  };

  // fuse() cannot fail (bounded work, covers instead of overflow); the status stays for callers.
  enum class Status { ok };

  explicit Fusion(const Config& config);
  ~Fusion();

  // hulls[i] lists sensor i's hulls; `space` is the surveilled space S (every result is clipped
  // to it). With `known`, explained known-body tuples are dropped (counted in stats().pruned);
  // with link_filter >= -1 only hulls of that link take part. Replaces `out`'s content.
  // With `voxels` (marked from these hulls, combined), partial tuples whose box holds no voxel
  // marked by every sensor are dropped (no completion can be non-empty; counted in
  // stats().voxel_pruned, a test of at most the box's voxel rows, not charged) and covers are
  // clipped to the box around the marked voxels they meet. With `work`, the spending is bounded
  // by it too and paid to it (covers counted as its fallbacks).
  // Runs on the threads of the calling task arena (parts: see fuse_in_parts); the result does not
  // depend on how many there are.
  Status fuse(std::span<const std::span<const ShadowHull>> hulls, const ConvexPolytope& space,
              ReusableList<FusedObject>& out, KnownSpace* known = nullptr, int link_filter = kAllLinks,
              const VoxelOccupancy* voxels = nullptr, WorkBudget* work = nullptr);
  static constexpr int kAllLinks = -1000;
  const Stats& stats() const { return stats_; }
  // Partial tuples the last fuse() dropped as explained.
  int pruned() const { return stats_.pruned; }

 private:
  // One depth-first search's state: the calling thread's, and one per chunk of parts.
  struct Search;
  // One part: the subtree under the pair (first-sensor hull, second-sensor candidate).
  struct Part {
    int head = 0, hull = 0;  // the first level's surviving intersection (heads_) and the second sensor's hull
    int search = 0;          // the search that ran it, and its objects there: [begin, end)
    int begin = 0, end = 0;
    int spent = 0;
  };

  // The whole search as parts in parallel, or the serial search after the first level (see above);
  // returns the clips spent.
  int fuse_in_parts(int budget, ReusableList<FusedObject>& out);
  void run_part(Part& p, int search, int allowance);
  // Refines the partial tuple of `level` (level[level - 1], or S) with the hulls of sensor
  // order_[level], spending at most `budget` clips; returns the clips spent.
  // all_known: every hull so far is a known body's; near: and their intersection is near the bodies.
  int descend(Search& s, int level, int budget, bool all_known, bool near, ReusableList<FusedObject>& out);
  // The candidate hull i of sensor order_[level] joins the partial tuple: its intersection, the
  // known space's and the voxels' tests, then the next level or the emitted object; returns the clips spent.
  int step(Search& s, int level, int i, int allowance, bool all_known, ReusableList<FusedObject>& out);
  // Emits the partial tuple of `level` as a cover of all its completions; returns the clips spent.
  int cover(Search& s, int level, int budget, bool all_known, ReusableList<FusedObject>& out);
  bool takes_part(const ShadowHull& h) const { return link_filter_ == kAllLinks || h.link == link_filter_; }
  // h may continue a partial tuple with this box: it takes part and the boxes meet.
  bool meets(const ShadowHull& h, const Aabb& box) const { return takes_part(h) && h.polytope.bounds().intersects(box); }
  // The hulls of `sensor` that may continue the partial tuple `so_far` (boxes meet). `last`: the
  // sensor completes the tuple; only then an all-known partial tuple near the bodies takes no known
  // hull (that completion is explained; before it, a completion through a later real hull may not be).
  void find_candidates(Search& s, int sensor, bool last, const ConvexPolytope& so_far, bool all_known, bool near,
                       std::vector<int>& out);
  // The unused sensor with the fewest candidates for `so_far` (ties: the fixed order); with
  // real_first, among those with a real candidate if any has one.
  int next_sensor(const Search& s, const ConvexPolytope& so_far, bool real_first) const;
  // Some unused sensor has a real (not known) hull whose box meets `box`.
  bool real_hull_ahead(const Search& s, const Aabb& box) const;
  // One grown body box holds `box` (so N does) and no real hull still to come meets it.
  bool body_held(const Search& s, const Aabb& box) const;
  // An all-known partial tuple whose members' boxes overlap in `overlap`: N holds the overlap (one
  // grown body box, or their union) and no real hull still to come meets it, so nothing in its
  // subtree stays (decided before the intersection, which the overlap holds).
  bool body_boxed(Search& s, const Aabb& overlap) const;
  // Every unused sensor's real hull meets `so_far` only inside that sensor's virtual hulls (for a
  // partial tuple near the bodies whose members lie in theirs: then every completion is
  // explained). Spends at most `budget` units (an intersection each, and the containment tests'
  // differences; out of budget: not explained); returns what it spent.
  int real_completions_explained(Search& s, const ConvexPolytope& so_far, int budget, bool& explained) const;

  Config config_;
  std::span<const std::span<const ShadowHull>> hulls_;
  std::vector<int> order_;             // sensors by ascending hull count
  std::unique_ptr<Search> main_;       // the calling thread's (the first level, the serial search)
  std::vector<std::unique_ptr<Search>> searches_;  // per chunk of parts
  ReusableList<ConvexPolytope> heads_;  // the first level's non-empty intersections
  std::vector<int> head_hull_;          // their first-sensor hull indices
  std::vector<Part> parts_;
  int slot_vertices_ = 0, slot_faces_ = 0;  // the largest polytope given to `out` so far
  const ConvexPolytope* space_ = nullptr;
  KnownSpace* known_ = nullptr;
  const VoxelOccupancy* voxels_ = nullptr;
  int link_filter_ = kAllLinks;
  Stats stats_;
};

}  // namespace cellwatch
