// The space the known bodies explain (paper step B): K ∩ N, where
//  - K = ∩ over sensors i of ∪ over sensor i's virtual hulls (the known bodies' shadows): the
//    points every sensor's view of a known body hides or shows — the intersection of the virtual
//    shadows over sensors, without enumerating its tuples;
//  - N = ∪ of the known bodies' boxes grown by known_extent (hidden space farther from every
//    known body stays an obstacle); no bodies: N is everything (the paper's unbounded K).
// Containment in a union of convex sets is decided exactly, by decomposing the polytope minus one
// member into convex pieces and recursing on the rest. Tolerance: a vertex within `tolerance`
// of a member counts as inside (known volumes and the robot's own fused pieces share faces).
#pragma once

#include <algorithm>
#include <span>
#include <vector>

#include "engine/shadow_hull.h"
#include "engine/work_budget.h"
#include "kernels/convex_polytope.h"
#include "kernels/intersect.h"
#include "kernels/reusable_list.h"

namespace cellwatch {

class KnownSpace {
 public:
  struct Config {
    double tolerance = 1e-6;  // metres; the only slack that removes space
    // Bounded latency: at most this many convex differences per query. When the budget runs out
    // the answer errs safe: "not explained", and remaining pieces count as unexplained whole.
    int max_differences = 256;
  };
  KnownSpace() : KnownSpace(Config{}) {}
  explicit KnownSpace(const Config& config) : config_(config) {}

  // This cycle's virtual hulls per sensor and grown body boxes (both must outlive the calls).
  void set(std::span<const std::span<const ShadowHull>> virtual_hulls, std::span<const ConvexPolytope> bodies);
  // The sets of `from` (which must stay set while this is used), with this object's own query
  // scratch: the same answers, for a thread that asks beside `from`'s.
  void share(const KnownSpace& from);
  // No known body is seen at all (nothing is explained).
  bool empty() const { return empty_; }

  // p ⊆ K ∩ N. `inside[i]` != 0 (when given, one flag per sensor) says the caller knows p lies in
  // one of sensor i's virtual hulls — p lies in a real known hull of sensor i, which lies within
  // its virtual segment's hull (SensorStage keys known pixels by virtual segment) — so that
  // sensor's union is not tested: the same answer, without its containment test.
  bool explains(const ConvexPolytope& p, std::span<const unsigned char> inside = {}) {
    return explains_within(p, config_.max_differences, inside);
  }
  // The same with at most max_differences convex differences (fewer errs safe: "not explained").
  bool explains_within(const ConvexPolytope& p, int max_differences, std::span<const unsigned char> inside = {});
  // explains(p) bounded by and charged to the cycle's budget (null: by max_differences alone).
  bool explains_paid(const ConvexPolytope& p, WorkBudget* work) {
    if (!work) return explains(p);
    const bool explained = explains_within(p, work->left());
    work->charge(last_differences());
    return explained;
  }
  // Convex differences the last explains took (its work: each clips a copy of p by a member's faces).
  int last_differences() const { return limit_ - std::max(budget_, 0); }
  // The last explains ran out of differences (its "not explained" may be the budget's).
  bool last_exhausted() const { return budget_ < 0; }
  // The point p_W lies in K ∩ N (within the tolerance).
  bool explains(const Vec3& p_W) const;
  // Some of p may be explained: known bodies are seen and p's box meets a grown body box (cheap).
  bool may_explain(const ConvexPolytope& p) const;
  // p ⊆ N (cheap: N is a union of boxes). A fused object made only of known-body hulls lies in K
  // by construction (each real known hull lies within its virtual segment's hull), so for such
  // objects this alone decides.
  bool near_bodies(const ConvexPolytope& p) { return near_bodies_within(p, config_.max_differences); }
  // The same with at most max_differences convex differences (fewer errs safe: "not near").
  bool near_bodies_within(const ConvexPolytope& p, int max_differences);
  // box ⊆ N, decided by one grown body box holding it (sufficient, not necessary: N is their
  // union). O(planes): for a partial tuple not yet intersected.
  bool bodies_hold(const Aabb& box) const;
  // Appends convex pieces whose union covers p \ (K ∩ N) (pieces may overlap); `inside` as for
  // explains (a sensor whose union holds p leaves no piece).
  void unexplained(const ConvexPolytope& p, ReusableList<ConvexPolytope>& out, std::span<const unsigned char> inside = {}) {
    unexplained_within(p, config_.max_differences, out, inside);
  }
  // The same with at most max_differences convex differences: when they run out, the pieces not
  // yet decomposed are appended whole (a superset of their rest: conservative).
  void unexplained_within(const ConvexPolytope& p, int max_differences, ReusableList<ConvexPolytope>& out,
                          std::span<const unsigned char> inside = {});

 private:
  using Members = std::vector<const ConvexPolytope*>;
  // Sizes the query scratch for the sets (no allocation in the queries after).
  void reserve_scratch();
  int best_member(const ConvexPolytope& p, const Members& members, bool& inside_one, bool& every_vertex);
  bool covered(const ConvexPolytope& p, const Members& members, int depth);
  // Every vertex of p lies in some member (a necessary condition of covered()).
  bool vertices_covered(const ConvexPolytope& p, const Members& members);
  void uncovered(const ConvexPolytope& p, const Members& members, int depth, ReusableList<ConvexPolytope>& out);
  // Convex pieces covering p \ c: p ∩ {beyond face i of c} ∩ {inside faces before i}.
  void difference(const ConvexPolytope& p, const ConvexPolytope& c, ReusableList<ConvexPolytope>& out);

  Config config_;
  std::vector<Members> sensors_;  // per sensor: its virtual hulls
  Members bodies_;
  Aabb bodies_bounds_;  // around every body: N lies in it
  bool empty_ = true;
  std::vector<unsigned char> used_;                   // per member of the set being tested
  std::vector<unsigned char> vertex_hit_;
  Members near_;             // vertices_covered(): the members whose box meets p's
  size_t last_failed_ = 0;   // the sensor whose vertex test failed the last explains
  int budget_ = 0;  // differences left in the current query
  int limit_ = 0;   // differences the current query started with
  std::vector<ReusableList<ConvexPolytope>> pieces_;  // per recursion depth
  PolytopeClipper clipper_;
  ConvexPolytope rest_;  // difference(): p inside the faces so far
};

}  // namespace cellwatch
