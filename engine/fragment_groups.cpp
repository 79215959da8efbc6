#include "engine/fragment_groups.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <memory>

#include "engine/interleaved_chunks.h"

namespace cellwatch {

bool FragmentGroups::groupable(std::span<const std::span<const ShadowHull>> hulls, const FusedObject& o) const {
  if (o.cover || o.all_known || o.group) return false;
  for (size_t i = 0; i < hulls.size(); ++i)
    if (o.tuple[i] >= 0 && hulls[i][o.tuple[i]].link >= 0) return true;  // some known member to vary
  return false;
}

int FragmentGroups::merge(std::span<const std::span<const ShadowHull>> hulls, const ConvexPolytope& space,
                          ReusableList<FusedObject>& objects, KnownSpace* known, WorkBudget* work) {
  if (!config_.merge) return 0;
  const int n = static_cast<int>(hulls.size());
  const int m = static_cast<int>(objects.size());
  if (static_cast<int>(key_.size()) < m) key_.resize(m);
  order_.clear();
  drop_.assign(m, 0);
  explained_.assign(m, 0);
  for (int j = 0; j < m; ++j) {
    const FusedObject& o = objects[j];
    if (!groupable(hulls, o)) continue;
    key_[j].assign(o.tuple.begin(), o.tuple.end());
    int unknown = 0;
    for (int i = 0; i < n; ++i) {
      if (key_[j][i] >= 0 && hulls[i][key_[j][i]].link >= 0) key_[j][i] = -1;
      unknown += key_[j][i] >= 0;
    }
    if (unknown >= std::max(1, config_.min_unknown)) order_.push_back(j);
  }
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return key_[a] < key_[b] || (key_[a] == key_[b] && a < b); });
  // In order (the budget's decisions): which groups are formed, and the box of each one's pieces.
  formed_.clear();
  for (size_t g = 0; g < order_.size();) {
    size_t end = g + 1;
    while (end < order_.size() && key_[order_[end]] == key_[order_[g]]) ++end;
    // The group's pieces the known space does not explain (explained ones stay: the robot itself).
    int first = -1, count = 0;
    Aabb box;
    for (size_t k = g; k < end; ++k) {
      const int j = order_[k];
      explained_[j] = known && end - g > 1 && !objects[j].unexplained && known->explains_paid(objects[j].polytope, work);
      if (explained_[j]) continue;
      if (first < 0) first = j;
      ++count;
      box.extend(objects[j].polytope.bounds());
    }
    const std::vector<int>& members = key_[order_[g]];
    const int clips = 1 + static_cast<int>(std::count_if(members.begin(), members.end(), [](int h) { return h >= 0; }));
    if (count >= 2 && work && !work->pay(clips)) {
      ++work->fallbacks().groups;
    } else if (count >= 2) {
      formed_.push_back({g, end, first, box});
    }
    g = end;
  }
  // The supersets, independent of each other: in parallel (engine/interleaved_chunks.h).
  const int count = static_cast<int>(formed_.size());
  const int chunks = interleaved_chunks(count);
  while (static_cast<int>(scratch_.size()) < chunks) scratch_.push_back(std::make_unique<Scratch>());
  tbb::parallel_for(0, chunks, [&](int c) {
    Scratch& s = *scratch_[static_cast<size_t>(c)];
    for (int f = c; f < count; f += chunks) {
      Formed& group = formed_[static_cast<size_t>(f)];
      s.acc = space;  // copy-assignment reuses the scratch's buffers
      bool nonempty = s.clipper.clip(s.acc, group.box);
      const std::vector<int>& key = key_[group.first];
      for (int i = 0; i < n && nonempty; ++i) {
        if (key[i] < 0) continue;
        nonempty = s.clipper.intersect(s.acc, hulls[i][key[i]].polytope, s.next);
        std::swap(s.acc, s.next);
      }
      group.nonempty = nonempty;
      if (!nonempty) continue;  // (cannot be empty: the pieces lie in it)
      // The group's first piece becomes the superset (each piece is in one group only). Copied,
      // not swapped: a slot grows only when a larger polytope lands in it (no allocation per
      // cycle once the sizes have been seen).
      FusedObject& o = objects[group.first];
      o.polytope = s.acc;
      o.tuple.assign(key.begin(), key.end());
      o.group = true;
      o.unexplained = false;  // a new polytope: not asked
    }
  });
  // The others of each formed group are merged away.
  int merged = 0;
  for (const Formed& group : formed_) {
    if (!group.nonempty) continue;
    for (size_t k = group.begin; k < group.end; ++k) {
      const int j = order_[k];
      if (j == group.first || explained_[j]) continue;
      drop_[j] = 1;
      ++merged;
    }
  }
  // Compact, keeping the order. Copied, not swapped: a swap moves buffers between slots, so a
  // large polytope later lands in a slot that gave its buffer away (allocations in cycles long
  // after warm-up, seen in the bench's pooled 640x480 cell); copies only ever grow a slot.
  int out = 0;
  for (int j = 0; j < m; ++j) {
    if (drop_[j]) continue;
    if (out != j) objects[out] = objects[j];
    ++out;
  }
  while (static_cast<int>(objects.size()) > out) objects.pop();
  return merged;
}

}  // namespace cellwatch
