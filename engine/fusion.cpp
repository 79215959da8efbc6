#include "engine/fusion.h"

#include <algorithm>
#include <numeric>

#include "sensors/config_error.h"
#include "sensors/number_text.h"

namespace cellwatch {

Fusion::Fusion(const Config& config) : config_(config) {
  if (config_.max_clips < 1)
    throw ConfigError("fusion: max_clips must be >= 1, got " + number_text(config_.max_clips));
}

Fusion::Status Fusion::fuse(std::span<const std::span<const ShadowHull>> hulls, const ConvexPolytope& space,
                            ReusableList<FusedObject>& out, KnownSpace* known, int link_filter,
                            const VoxelOccupancy* voxels, WorkBudget* work) {
  out.clear();
  voxels_ = voxels;
  known_ = known && !known->empty() ? known : nullptr;
  link_filter_ = link_filter;
  const int n = static_cast<int>(hulls.size());
  stats_.clips = stats_.covers = stats_.known_covers = stats_.pruned = stats_.explained = stats_.voxel_pruned = 0;
  stats_.tried.assign(n, 0);
  stats_.survived.assign(n, 0);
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
  chosen_.assign(n, -1);
  inside_.assign(n, 0);
  if (static_cast<int>(level_.size()) < n + 1) level_.resize(n + 1);
  if (static_cast<int>(candidates_.size()) < n) candidates_.resize(n);
  int budget = config_.max_clips;
  if (work) budget = std::min(budget, work->allowance(static_cast<int>(config_.later_share * work->limit())));
  stats_.clips = descend(0, budget, true, false, out);
  if (work) {
    work->charge(stats_.clips);
    work->fallbacks().covers += stats_.covers;
  }
  return Status::ok;
}

int Fusion::descend(int level, int budget, bool all_known, bool near, ReusableList<FusedObject>& out) {
  const int n = static_cast<int>(order_.size());
  const int sensor = order_[level];
  const ConvexPolytope& so_far = level == 0 ? *space_ : level_[level - 1];
  const auto hulls = hulls_[sensor];
  std::vector<int>& candidates = candidates_[level];
  candidates.clear();
  for (int i = 0; i < static_cast<int>(hulls.size()); ++i) {
    if (!takes_part(hulls[i])) continue;
    if (known_ && all_known && near && hulls[i].link >= 0) {  // an explained all-known continuation
      ++stats_.pruned;
      continue;
    }
    if (hulls[i].polytope.bounds().intersects(so_far.bounds())) candidates.push_back(i);
  }
  const int count = static_cast<int>(candidates.size());
  if (count > budget) return cover(level, budget, all_known, out);

  int spent = 0;
  for (int k = 0; k < count; ++k) {
    // This candidate may spend all that is left except a reserve for each sibling after it.
    const int left = budget - spent, after = count - k - 1;
    const int reserve = after > 0 ? std::max(1, left / (2 * (after + 1))) : 0;
    const int allowance = left - after * reserve;  // >= 1, since left >= count - k
    const int i = candidates[k];
    const ShadowHull& h = hulls[i];
    const bool known_here = all_known && h.link >= 0;
    ConvexPolytope& here = level_[level];
    ++spent;
    ++stats_.tried[level];
    if (!clipper_.intersect(so_far, h.polytope, here)) continue;
    ++stats_.survived[level];
    chosen_[sensor] = i;
    inside_[sensor] = h.link >= 0;
    int left_here = allowance - 1;
    // From the second sensor on, an all-known intersection is usually compact enough to test
    // (charged its differences; out of budget it is "not near", and the tuple goes on).
    bool near_here = false;
    if (known_ && known_here && level >= 1) {
      near_here = known_->near_bodies_within(here, left_here);
      spent += known_->last_differences();
      left_here -= known_->last_differences();
    }
    if (near_here && level + 1 == n) {
      ++stats_.pruned;
      continue;
    }
    const bool last = level + 1 == n;
    if (!last && voxels_ && level >= 1 && !voxels_->any_marked(here.bounds())) {
      ++stats_.voxel_pruned;
      continue;
    }
    bool unexplained = false;
    if (last && known_ && !known_here) {
      // A complete mixed tuple the known space explains is the robot itself: the collision check
      // would only skip it (and fragment groups keep it apart), so it is not emitted. Charged its
      // differences; one that ran out is emitted unasked (the collision check asks again).
      const bool explained = known_->explains_within(here, left_here, inside_);
      spent += known_->last_differences();
      left_here -= known_->last_differences();
      if (explained) {
        ++stats_.explained;
        continue;
      }
      unexplained = !known_->last_exhausted();
    }
    // A mixed partial tuple the known space already explains: so is every completion, so its
    // subtree is dropped. The test costs a unit and one per convex difference it took (at most
    // what is left here).
    if (!last && known_ && !known_here && level >= 1 && left_here >= 2) {
      const bool explained = known_->explains_within(here, left_here - 2, inside_);
      const int cost = 1 + known_->last_differences();
      spent += cost;
      left_here -= cost;
      if (explained) {
        ++stats_.explained;
        continue;
      }
    }
    if (!last) {
      spent += descend(level + 1, left_here, known_here, near_here, out);
      continue;
    }
    FusedObject& o = out.push();
    emit(o, here);
    o.tuple.assign(chosen_.begin(), chosen_.end());
    o.cover = o.group = false;
    o.unexplained = unexplained;
    o.all_known = true;
    for (int s = 0; s < n; ++s) o.all_known = o.all_known && hulls_[s][chosen_[s]].link >= 0;
  }
  chosen_[sensor] = -1;
  inside_[sensor] = 0;
  return spent;
}

int Fusion::cover(int level, int budget, bool all_known, ReusableList<FusedObject>& out) {
  const int n = static_cast<int>(order_.size());
  cover_ = level == 0 ? *space_ : level_[level - 1];
  int spent = 0;
  if (voxels_ && budget > 0) {  // every completion lies in voxels marked by every sensor
    ++spent;
    if (!clipper_.clip(cover_, voxels_->marked_bounds(cover_.bounds()))) return spent;
  }
  // Every completion lies, for each remaining sensor, in one of its hulls that meets the partial
  // tuple: clip to the box around those (while the budget lasts); none at all: no completion.
  for (int l = level; l < n; ++l) {
    Aabb box;
    for (const ShadowHull& h : hulls_[order_[l]])
      if (takes_part(h) && h.polytope.bounds().intersects(cover_.bounds())) box.extend(h.polytope.bounds());
    if (box.empty()) return spent;
    if (spent == budget) continue;
    ++spent;
    if (!clipper_.clip(cover_, box)) return spent;
  }
  FusedObject& o = out.push();
  emit(o, cover_);
  o.tuple.assign(chosen_.begin(), chosen_.end());  // -1 for the sensors not intersected
  o.cover = true;
  o.group = o.unexplained = false;
  o.all_known = false;  // not every sensor's hull is in it: nothing is explained by construction
  ++stats_.covers;
  stats_.known_covers += all_known && level > 0;
  return spent;
}

void Fusion::emit(FusedObject& o, const ConvexPolytope& p) {
  const int vertices = static_cast<int>(p.vertices().size()), faces = p.face_count();
  slot_vertices_ = std::max(slot_vertices_, vertices);
  slot_faces_ = std::max(slot_faces_, faces);
  // A closed polytope's faces list each edge twice: 2E = 2(V + F - 2) vertex indices (Euler).
  o.polytope.reserve(slot_vertices_, slot_faces_, 2 * (slot_vertices_ + slot_faces_));
  o.polytope = p;  // copy-assign reuses o's buffers
}

}  // namespace cellwatch
