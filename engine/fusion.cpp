#include "engine/fusion.h"

#include <algorithm>
#include <numeric>

namespace cellwatch {

Fusion::Status Fusion::fuse(std::span<const std::span<const ShadowHull>> hulls, const ConvexPolytope& space,
                            ReusableList<FusedObject>& out, KnownSpace* known, int link_filter) {
  out.clear();
  known_ = known && !known->empty() ? known : nullptr;
  link_filter_ = link_filter;
  pruned_ = 0;
  const int n = static_cast<int>(hulls.size());
  if (n == 0) return Status::ok;
  hulls_ = hulls;
  space_ = &space;
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return hulls[a].size() < hulls[b].size(); });
  chosen_.assign(n, -1);
  if (static_cast<int>(level_.size()) < n + 1) level_.resize(n + 1);
  return descend(0, true, false, out) ? Status::ok : Status::overflow;
}

bool Fusion::descend(int level, bool all_known, bool near, ReusableList<FusedObject>& out) {
  const int n = static_cast<int>(order_.size());
  const int sensor = order_[level];
  const ConvexPolytope& so_far = level == 0 ? *space_ : level_[level - 1];
  const auto candidates = hulls_[sensor];
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    if (link_filter_ != kAllLinks && candidates[i].link != link_filter_) continue;
    const bool known_here = all_known && candidates[i].link >= 0;
    if (known_ && known_here && near) {  // an explained all-known continuation
      ++pruned_;
      continue;
    }
    const ConvexPolytope& hull = candidates[i].polytope;
    if (!hull.bounds().intersects(so_far.bounds())) continue;
    ConvexPolytope& here = level_[level];
    if (!clipper_.intersect(so_far, hull, here)) continue;
    chosen_[sensor] = i;
    // From the second sensor on, an all-known intersection is usually compact enough to test.
    const bool near_here = known_ && known_here && level >= 1 && known_->near_bodies(here);
    if (near_here && level + 1 == n) {
      ++pruned_;
      continue;
    }
    if (level + 1 < n) {
      if (!descend(level + 1, known_here, near_here, out)) return false;
      continue;
    }
    if (static_cast<int>(out.size()) >= config_.max_objects) return false;
    FusedObject& o = out.push();
    o.polytope = here;  // copy-assign reuses o's buffers
    o.tuple.assign(chosen_.begin(), chosen_.end());
    o.all_known = true;
    for (int s = 0; s < n; ++s) o.all_known = o.all_known && hulls_[s][chosen_[s]].link >= 0;
  }
  return true;
}

}  // namespace cellwatch
