#include "engine/known_fragments.h"

namespace cellwatch {

void KnownFragments::merge(std::span<const ShadowHull> real, std::span<const ShadowHull> known,
                           ReusableList<ShadowHull>& out, std::vector<int>& source) {
  out.clear();
  source.clear();
  const int n = static_cast<int>(real.size());
  const int m = static_cast<int>(known.size());
  group_.assign(n, -1);
  size_.assign(m, 0);
  entry_.assign(m, -1);
  box_.assign(m, Aabb{});
  for (int h = 0; h < n && config_.merge; ++h) {
    if (real[h].link < 0) continue;
    for (int v = 0; v < m && group_[h] < 0; ++v) {
      if (known[v].link != real[h].link) continue;
      const ConvexPolytope& V = known[v].polytope;
      bool inside = V.bounds().inflated(config_.tolerance).intersects(real[h].polytope.bounds());
      for (const Vec3& p : real[h].polytope.vertices()) inside = inside && V.contains(p, config_.tolerance);
      if (inside) group_[h] = v;
    }
    if (group_[h] >= 0) ++size_[group_[h]];
  }
  for (int h = 0; h < n; ++h) {
    const int v = group_[h];
    if (v < 0 || size_[v] == 1) {  // unknown, in no single virtual hull, or a lone fragment
      out.push() = real[h];        // copy-assignment reuses the element's buffers
      source.push_back(h);
      continue;
    }
    if (entry_[v] < 0) {  // the group's entry, where its first fragment was
      entry_[v] = static_cast<int>(out.size());
      ShadowHull& g = out.push();
      g.sensor = real[h].sensor;
      g.segment = real[h].segment;
      g.link = real[h].link;
      g.pixels = 0;
      source.push_back(h);
    }
    out[entry_[v]].pixels += real[h].pixels;
    box_[v].extend(real[h].polytope.bounds());
  }
  for (int v = 0; v < m; ++v) {
    if (entry_[v] < 0) continue;
    ConvexPolytope& p = out[entry_[v]].polytope;
    p = known[v].polytope;
    clipper_.clip(p, box_[v]);  // not empty: the fragments lie in both
  }
}

}  // namespace cellwatch
