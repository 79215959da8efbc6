#include "engine/fusion.h"

#include <algorithm>
#include <atomic>
#include <numeric>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "engine/interleaved_chunks.h"
#include "kernels/distance.h"
#include "sensors/config_error.h"
#include "sensors/number_text.h"

namespace cellwatch {

struct Fusion::Search {
  PolytopeClipper clipper;
  std::vector<int> chosen;            // chosen[sensor] = hull index on the current path, or -1
  // inside[sensor]: that hull is a known body's, so the path's intersection lies in one of the
  // sensor's virtual hulls (KnownSpace then skips that sensor's containment test).
  std::vector<unsigned char> inside;
  std::vector<int> sensor_at;         // sensor_at[k]: the sensor of level k on the current path
  std::vector<unsigned char> used;    // used[sensor]: it has a level on the current path
  std::vector<ConvexPolytope> level;  // level[k] = intersection of the first k+1 chosen hulls
  const ConvexPolytope* head = nullptr;  // a part's first level, instead of level[0]
  std::vector<std::vector<int>> candidates;  // per level: hulls whose boxes meet the partial tuple
  ConvexPolytope cover;
  ConvexPolytope probe;                  // a partial tuple met by one real hull ahead
  ConvexPolytope overlap;                // body_boxed(): the overlap of two members' boxes
  std::vector<unsigned char> only;       // "inside" for every sensor but one: test that one alone
  KnownSpace own_known;  // a part search's copy of the known space's sets
  KnownSpace* known = nullptr;
  ReusableList<FusedObject> out;  // a part search's objects (the parts' ranges)
  int slot_vertices = 0, slot_faces = 0;
  std::atomic<int>* total = nullptr;  // the parallel round's clips so far, over every part
  int cap = 0;                         // and what it may spend
  bool overrun = false;                // the round spent more: this search stopped
  Stats stats;                         // its counters (clips are counted by fuse)

  void start(int sensors, KnownSpace* k) {
    chosen.assign(sensors, -1);
    inside.assign(sensors, 0);
    only.assign(sensors, 1);
    sensor_at.assign(sensors, -1);
    used.assign(sensors, 0);
    if (static_cast<int>(level.size()) < sensors + 1) level.resize(sensors + 1);
    if (static_cast<int>(candidates.size()) < sensors) candidates.resize(sensors);
    known = k;
    head = nullptr;
    total = nullptr;
    overrun = false;
    out.clear();
    stats.reset_counts(sensors);
  }
};

void Fusion::Stats::reset_counts(int sensors) {
  covers = known_covers = pruned = explained = voxel_pruned = body_boxed = 0;
  tried.assign(sensors, 0);
  survived.assign(sensors, 0);
}

void Fusion::Stats::add_counts(const Stats& s) {
  covers += s.covers;
  known_covers += s.known_covers;
  pruned += s.pruned;
  explained += s.explained;
  voxel_pruned += s.voxel_pruned;
  body_boxed += s.body_boxed;
  for (size_t l = 0; l < tried.size() && l < s.tried.size(); ++l) tried[l] += s.tried[l], survived[l] += s.survived[l];
}

namespace {

// body_boxed(): convex differences of a box by the grown body boxes (a box across two or three of
// them takes a few; more: not decided, and the tuple is intersected).
constexpr int kBoxDifferences = 8;

// A partial tuple of two members or more and the next candidate hull: their GJK separating axis
// (a certificate: a gap over every vertex of both) says "empty" for about 2.5k cycles, where the
// clipper finds out after loading the subject and some cuts (about 10-14k cycles in
// eight_sensors' deep levels: most of the empty ones there are separated edge to edge, which the
// clipper's box and face-plane tests do not see). At the first two levels (a hull with S, two
// hulls with each other) the clipper's face-plane test already catches the empty ones cheaply.
// Exact: with a certified gap the intersection is empty (a polytope's planes lie within round-off
// of its vertices); an undecided or failed GJK leaves it to the clipper. Both callers ask it only
// of hulls whose boxes meet the partial tuple's (candidates, real hulls ahead).
bool certainly_disjoint(const ConvexPolytope& a, const ConvexPolytope& b) {
  return overlap(a, b) == OverlapStatus::disjoint;
}

// Copies p into an output slot, first reserved to the largest polytope any slot of the list has
// received (with headroom): slots trade places when fragment groups compact the list, so a slot
// sized only for its own past would grow again whenever a larger one lands in it.
void fill_slot(FusedObject& o, const ConvexPolytope& p, int& slot_vertices, int& slot_faces) {
  slot_vertices = std::max(slot_vertices, static_cast<int>(p.vertices().size()));
  slot_faces = std::max(slot_faces, p.face_count());
  // A closed polytope's faces list each edge twice: 2E = 2(V + F - 2) vertex indices (Euler).
  o.polytope.reserve(slot_vertices, slot_faces, 2 * (slot_vertices + slot_faces));
  o.polytope = p;  // copy-assign reuses o's buffers
}

}  // namespace

Fusion::Fusion(const Config& config) : config_(config), main_(std::make_unique<Search>()) {
  if (config_.max_clips < 1)
    throw ConfigError("fusion: max_clips must be >= 1, got " + number_text(config_.max_clips));
}

Fusion::~Fusion() = default;

Fusion::Status Fusion::fuse(std::span<const std::span<const ShadowHull>> hulls, const ConvexPolytope& space,
                            ReusableList<FusedObject>& out, KnownSpace* known, int link_filter,
                            const VoxelOccupancy* voxels, WorkBudget* work) {
  out.clear();
  voxels_ = voxels;
  known_ = known && !known->empty() ? known : nullptr;
  link_filter_ = link_filter;
  const int n = static_cast<int>(hulls.size());
  stats_.reset_counts(n);
  stats_.clips = stats_.parts = 0;
  stats_.overrun = false;
  if (n == 0) {
    stats_.order.clear();
    return Status::ok;
  }
  hulls_ = hulls;
  space_ = &space;
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  // Ties by index: a stable order without stable_sort's temporary buffer (an allocation per cycle).
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    return hulls[a].size() < hulls[b].size() || (hulls[a].size() == hulls[b].size() && a < b);
  });
  stats_.order.assign(order_.begin(), order_.end());
  main_->start(n, known_);
  for (auto& s : searches_) s->start(n, nullptr);
  int budget = config_.max_clips;
  if (work) budget = std::min(budget, work->allowance(static_cast<int>(config_.later_share * work->limit())));
  stats_.clips = n >= 2 ? fuse_in_parts(budget, out) : descend(*main_, 0, budget, true, false, out);
  stats_.add_counts(main_->stats);
  for (const auto& s : searches_) stats_.add_counts(s->stats);
  if (work) {
    work->charge(stats_.clips);
    work->fallbacks().covers += stats_.covers;
  }
  return Status::ok;
}

int Fusion::fuse_in_parts(int budget, ReusableList<FusedObject>& out) {
  const int n = static_cast<int>(order_.size());
  Search& m = *main_;
  std::vector<int>& first = m.candidates[0];
  find_candidates(m, order_[0], n == 1, *space_, true, false, first);
  if (static_cast<int>(first.size()) > budget) return descend(m, 0, budget, true, false, out);  // a cover of S
  // The first level on this thread; its intersections are the parts' heads.
  heads_.clear();
  head_hull_.clear();
  parts_.clear();
  int spent = 0;
  const auto first_hulls = hulls_[order_[0]];
  for (const int i : first) {
    ++spent;
    ++m.stats.tried[0];
    ConvexPolytope& head = heads_.push();
    if (!m.clipper.intersect(*space_, first_hulls[i].polytope, head)) {
      heads_.pop();
      continue;
    }
    ++m.stats.survived[0];
    const int h = static_cast<int>(head_hull_.size());
    head_hull_.push_back(i);
    find_candidates(m, order_[1], n == 2, head, first_hulls[i].link >= 0, false, m.candidates[1]);
    for (const int j : m.candidates[1]) parts_.push_back({h, j});
  }
  const int count = static_cast<int>(parts_.size()), left = budget - spent;
  stats_.parts = count;
  if (count == 0) return spent;
  if (count > left) {  // not a clip for each part: the serial search, with covers
    stats_.parts = 0;
    m.start(n, known_);
    m.stats.tried[0] = spent, m.stats.survived[0] = static_cast<int>(heads_.size());  // the first level's work
    return spent + descend(m, 0, left, true, false, out);
  }
  // Parts in interleaved chunks, a few per thread (balance), each chunk with its own search: what a
  // search does depends on the input only, so its buffers settle like the serial search's.
  const int chunks = interleaved_chunks(count);
  while (static_cast<int>(searches_.size()) < chunks) {
    searches_.push_back(std::make_unique<Search>());
    searches_.back()->start(n, nullptr);
  }
  std::atomic<int> total{0};  // every part's clips and differences so far
  for (int c = 0; c < chunks; ++c) {  // the searches this round uses
    Search& s = *searches_[static_cast<size_t>(c)];
    if (known_) s.own_known.share(*known_);
    s.known = known_ ? &s.own_known : nullptr;
    s.total = &total;
    s.cap = left;
  }
  // Each part may spend all that is left (one that needs more makes the whole exceed it anyway).
  tbb::parallel_for(0, chunks, [&](int c) {
    for (int p = c; p < count && total.load(std::memory_order_relaxed) <= left; p += chunks) run_part(parts_[p], c, left);
  });
  if (total.load() > left) {
    // An overrun: where the parts stopped depends on the threads, so none of it is kept. Each
    // first-level intersection holds all its completions: a cover (no clip left to refine it).
    for (auto& s : searches_) s->start(n, nullptr);
    stats_.overrun = true;
    for (int h = 0; h < static_cast<int>(heads_.size()); ++h) {
      FusedObject& o = out.push();
      fill_slot(o, heads_[h], slot_vertices_, slot_faces_);
      o.tuple.assign(n, -1);
      o.tuple[order_[0]] = head_hull_[h];
      o.cover = true;
      o.group = o.unexplained = o.all_known = false;
      ++m.stats.covers;
      m.stats.known_covers += first_hulls[head_hull_[h]].link >= 0;
    }
    return budget;
  }
  for (const Part& p : parts_) {
    spent += p.spent;
    const Search& s = *searches_[p.search];
    for (int k = p.begin; k < p.end; ++k) {  // in part order: the serial search's order
      const FusedObject& from = s.out[k];
      FusedObject& o = out.push();
      fill_slot(o, from.polytope, slot_vertices_, slot_faces_);
      o.tuple.assign(from.tuple.begin(), from.tuple.end());
      o.all_known = from.all_known;
      o.cover = from.cover;
      o.group = from.group;
      o.unexplained = from.unexplained;
    }
  }
  return spent;
}

void Fusion::run_part(Part& p, int search, int allowance) {
  Search& s = *searches_[static_cast<size_t>(search)];
  std::fill(s.chosen.begin(), s.chosen.end(), -1);
  std::fill(s.inside.begin(), s.inside.end(), 0);
  std::fill(s.used.begin(), s.used.end(), 0);
  const int first = head_hull_[p.head];
  const bool known_head = hulls_[order_[0]][first].link >= 0;
  s.chosen[order_[0]] = first;
  s.inside[order_[0]] = known_head;
  s.sensor_at[0] = order_[0], s.sensor_at[1] = order_[1];
  s.used[order_[0]] = s.used[order_[1]] = 1;
  s.head = &heads_[p.head];
  p.search = search;
  p.begin = static_cast<int>(s.out.size());
  p.spent = step(s, 1, p.hull, allowance, known_head, s.out);
  if (s.overrun) p.spent = 0;  // discarded
  p.end = static_cast<int>(s.out.size());
}

void Fusion::find_candidates(Search& s, int sensor, bool last, const ConvexPolytope& so_far, bool all_known,
                             bool near, std::vector<int>& out) {
  const auto hulls = hulls_[sensor];
  out.clear();
  for (int i = 0; i < static_cast<int>(hulls.size()); ++i) {
    if (!takes_part(hulls[i])) continue;
    if (s.known && last && all_known && near && hulls[i].link >= 0) {  // an explained all-known completion
      ++s.stats.pruned;
      continue;
    }
    if (hulls[i].polytope.bounds().intersects(so_far.bounds())) out.push_back(i);
  }
}

int Fusion::next_sensor(const Search& s, const ConvexPolytope& so_far, bool real_first) const {
  const Aabb& box = so_far.bounds();
  int best = -1, best_rank = 0;
  for (const int sensor : order_) {
    if (s.used[sensor]) continue;
    int count = 0;
    bool real = false;
    for (const ShadowHull& h : hulls_[sensor]) {
      if (!meets(h, box)) continue;
      ++count;
      real = real || h.link < 0;
    }
    if (count == 0) return sensor;  // no completion: the partial tuple ends here
    const int rank = real_first && !real ? count + (1 << 20) : count;
    if (best < 0 || rank < best_rank) best = sensor, best_rank = rank;
  }
  return best;
}

bool Fusion::real_hull_ahead(const Search& s, const Aabb& box) const {
  for (int sensor = 0; sensor < static_cast<int>(hulls_.size()); ++sensor) {
    if (s.used[sensor]) continue;
    for (const ShadowHull& h : hulls_[sensor])
      if (h.link < 0 && meets(h, box)) return true;
  }
  return false;
}

bool Fusion::body_held(const Search& s, const Aabb& box) const {
  return s.known->bodies_hold(box) && !real_hull_ahead(s, box);
}

bool Fusion::body_boxed(Search& s, const Aabb& overlap) const {
  if (s.known->bodies_hold(overlap)) return !real_hull_ahead(s, overlap);  // body_held, or no union helps
  // An overlap across body boxes: their union, by a few differences of the box (a fraction of the
  // tuple's clip, and covered by its unit of the budget: at most kBoxDifferences per tuple tried).
  if (overlap.empty() || real_hull_ahead(s, overlap)) return false;
  s.overlap.set_box(overlap);
  return s.known->near_bodies_within(s.overlap, kBoxDifferences);
}

int Fusion::real_completions_explained(Search& s, const ConvexPolytope& so_far, int budget, bool& explained) const {
  explained = false;
  int cost = 0;
  for (int sensor = 0; sensor < static_cast<int>(hulls_.size()); ++sensor) {
    if (s.used[sensor]) continue;
    s.only[sensor] = 0;
    for (const ShadowHull& h : hulls_[sensor]) {
      if (h.link >= 0 || !meets(h, so_far.bounds())) continue;
      if (cost >= budget) {
        s.only[sensor] = 1;
        return cost;  // out of budget: not explained
      }
      ++cost;
      if (certainly_disjoint(so_far, h.polytope) || !s.clipper.intersect(so_far, h.polytope, s.probe)) continue;
      const bool in = s.known->explains_within(s.probe, budget - cost, s.only);
      cost += s.known->last_differences();
      if (!in) {
        s.only[sensor] = 1;
        return cost;
      }
    }
    s.only[sensor] = 1;
  }
  explained = true;
  return cost;
}

int Fusion::descend(Search& s, int level, int budget, bool all_known, bool near, ReusableList<FusedObject>& out) {
  const ConvexPolytope& so_far = level == 0 ? *space_ : level == 1 && s.head ? *s.head : s.level[level - 1];
  // The first two levels in the fixed order (the parts are pairs of them); after that the sensor
  // with the fewest candidates first: a sensor that sees the partial tuple's box as free ends it
  // before the others multiply it.
  // An all-known partial tuple near the bodies goes on only through a real hull still to come:
  // the sensors that have one first, so that its all-known branches run out of them soon.
  const int sensor = level < 2 ? order_[level] : next_sensor(s, so_far, s.known && all_known && near);
  std::vector<int>& candidates = s.candidates[level];
  find_candidates(s, sensor, level + 1 == static_cast<int>(order_.size()), so_far, all_known, near, candidates);
  const int count = static_cast<int>(candidates.size());
  if (count > budget) {
    const int spent = cover(s, level, budget, all_known, out);
    if (s.total) s.total->fetch_add(spent, std::memory_order_relaxed);
    return spent;
  }

  s.sensor_at[level] = sensor;
  s.used[sensor] = 1;
  int spent = 0;
  for (int k = 0; k < count; ++k) {
    // This candidate may spend all that is left except a reserve for each sibling after it.
    const int left = budget - spent, after = count - k - 1;
    const int reserve = after > 0 ? std::max(1, left / (2 * (after + 1))) : 0;
    const int allowance = left - after * reserve;  // >= 1, since left >= count - k
    spent += step(s, level, candidates[k], allowance, all_known, out);
    if (s.overrun) break;
  }
  s.chosen[sensor] = -1;
  s.inside[sensor] = 0;
  s.used[sensor] = 0;
  return spent;
}

int Fusion::step(Search& s, int level, int i, int allowance, bool all_known, ReusableList<FusedObject>& out) {
  const int n = static_cast<int>(order_.size());
  const int sensor = s.sensor_at[level];
  const ConvexPolytope& so_far = level == 0 ? *space_ : level == 1 && s.head ? *s.head : s.level[level - 1];
  const ShadowHull& h = hulls_[sensor][i];
  const bool known_here = all_known && h.link >= 0;
  ConvexPolytope& here = s.level[level];
  int spent = 1;
  if (s.total && s.total->fetch_add(1, std::memory_order_relaxed) >= s.cap) {
    s.overrun = true;  // the parallel round ran over: stop (its work is discarded)
    return spent;
  }
  ++s.stats.tried[level];
  // The rule below for all-known partial tuples near the bodies, decided before the intersection
  // where it can be (body_boxed): such tuples took 88-98 % of the paper cell's clipping time.
  const bool boxable = known_here && s.known;
  if (boxable && body_boxed(s, so_far.bounds().intersection(h.polytope.bounds()))) {
    ++s.stats.body_boxed;
    return spent;
  }
  if (level >= 2 && certainly_disjoint(so_far, h.polytope)) return spent;
  // The same rule, asked again of the clipped part's box after each cut: it usually shrinks into a
  // body box long before the last cut (92 % of those the rule above left in the bench's paper row,
  // at a quarter of their clipping time).
  const auto settled = [&](const Aabb& box) { return boxable && body_held(s, box); };
  const PolytopeClipper::Outcome outcome = s.clipper.intersect_unless(so_far, h.polytope, here, settled);
  if (outcome == PolytopeClipper::Outcome::settled) ++s.stats.body_boxed;
  if (outcome != PolytopeClipper::Outcome::intersected) return spent;
  ++s.stats.survived[level];
  s.chosen[sensor] = i;
  s.inside[sensor] = h.link >= 0;
  int left_here = allowance - 1;
  // Work beyond the intersection: spent here, out of what is left, and counted for the round.
  const auto charge = [&](int cost) {
    spent += cost;
    left_here -= cost;
    if (s.total) s.total->fetch_add(cost, std::memory_order_relaxed);
  };
  KnownSpace* known = s.known;
  // From the second sensor on, an all-known intersection is usually compact enough to test
  // (charged its differences; out of budget it is "not near", and the tuple goes on).
  bool near_here = false;
  if (known && known_here && level >= 1) {
    near_here = known->near_bodies_within(here, left_here);
    charge(known->last_differences());
  }
  // Near the bodies, an all-known partial tuple's all-known completions are explained: what may
  // stay goes through a real hull of a sensor still to come. None of those meets it (always so
  // at the last level): nothing in its subtree stays.
  if (near_here && !real_hull_ahead(s, here.bounds())) {
    ++s.stats.pruned;
    return spent;
  }
  const bool last = level + 1 == n;
  if (!last && voxels_ && level >= 1 && !voxels_->any_marked(here.bounds())) {
    ++s.stats.voxel_pruned;
    return spent;
  }
  bool unexplained = false;
  if (last && known && !known_here) {
    // A complete mixed tuple the known space explains is the robot itself: the collision check
    // would only skip it (and fragment groups keep it apart), so it is not emitted. Charged its
    // differences; one that ran out is emitted unasked (the collision check asks again).
    const bool explained = known->explains_within(here, left_here, s.inside);
    charge(known->last_differences());
    if (explained) {
      ++s.stats.explained;
      return spent;
    }
    unexplained = !known->last_exhausted();
  }
  // A partial tuple the known space already explains: so is every completion, so its subtree is
  // dropped. Asked of mixed partial tuples and of all-known ones near the bodies (those lie in K
  // for their own sensors by construction, but a completion through a real hull of a later sensor
  // is explained only if that sensor's virtual hulls hold it too: not dropped unasked). The test
  // costs a unit and one per convex difference it took (at most what is left here).
  if (!last && known && (!known_here || near_here) && level >= 1 && left_here >= 2) {
    const bool explained = known->explains_within(here, left_here - 2, s.inside);
    charge(1 + known->last_differences());
    if (explained) {
      ++s.stats.explained;
      return spent;
    }
  }
  // A partial tuple near the bodies whose real members lie in their sensors' virtual hulls, and
  // which every real hull still to come meets only inside that hull's own sensor's virtual hulls:
  // every completion is explained (each member's sensor holds it: the known members by
  // construction, the real ones by these tests), so its subtree is dropped. For an all-known one
  // near the bodies the first half holds by construction. Each intersection costs a unit, each
  // test a unit and its differences; the second half stops at the first real hull that leaves.
  bool members_inside = near_here;
  if (!members_inside && !last && known && !known_here && level >= 1 && left_here >= 3) {
    for (int k = 0; k <= level; ++k) s.only[s.sensor_at[k]] = s.inside[s.sensor_at[k]];  // the real members' sensors
    members_inside = known->explains_within(here, left_here - 2, s.only);
    for (int k = 0; k <= level; ++k) s.only[s.sensor_at[k]] = 1;
    charge(1 + known->last_differences());
  }
  if (!last && members_inside && left_here >= 2) {
    bool explained = false;
    charge(real_completions_explained(s, here, left_here - 1, explained));
    if (explained) {
      ++s.stats.explained;
      return spent;
    }
  }
  if (!last) return spent + descend(s, level + 1, left_here, known_here, near_here, out);
  FusedObject& o = out.push();
  fill_slot(o, here, s.slot_vertices, s.slot_faces);
  o.tuple.assign(s.chosen.begin(), s.chosen.end());
  o.cover = o.group = false;
  o.unexplained = unexplained;
  o.all_known = true;
  for (int k = 0; k < n; ++k) o.all_known = o.all_known && hulls_[k][s.chosen[k]].link >= 0;
  return spent;
}

int Fusion::cover(Search& s, int level, int budget, bool all_known, ReusableList<FusedObject>& out) {
  s.cover = level == 0 ? *space_ : level == 1 && s.head ? *s.head : s.level[level - 1];
  int spent = 0;
  if (voxels_ && budget > 0) {  // every completion lies in voxels marked by every sensor
    ++spent;
    if (!s.clipper.clip(s.cover, voxels_->marked_bounds(s.cover.bounds()))) return spent;
  }
  // Every completion lies, for each remaining sensor, in one of its hulls that meets the partial
  // tuple: clip to the box around those (while the budget lasts); none at all: no completion.
  for (const int sensor : order_) {
    if (s.used[sensor]) continue;
    Aabb box;
    for (const ShadowHull& h : hulls_[sensor])
      if (meets(h, s.cover.bounds())) box.extend(h.polytope.bounds());
    if (box.empty()) return spent;
    if (spent == budget) continue;
    ++spent;
    if (!s.clipper.clip(s.cover, box)) return spent;
  }
  FusedObject& o = out.push();
  fill_slot(o, s.cover, s.slot_vertices, s.slot_faces);
  o.tuple.assign(s.chosen.begin(), s.chosen.end());  // -1 for the sensors not intersected
  o.cover = true;
  o.group = o.unexplained = false;
  o.all_known = false;  // not every sensor's hull is in it: nothing is explained by construction
  ++s.stats.covers;
  s.stats.known_covers += all_known && level > 0;
  return spent;
}

}  // namespace cellwatch
