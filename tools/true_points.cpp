#include "tools/true_points.h"

#include <algorithm>
#include <cmath>

namespace cellwatch::tools {

namespace {

// One-sided 95 % Wilson score upper bound on a binomial rate k / n. It treats the points as
// independent draws; points of one cycle share that cycle's noise, so it is a rate per point
// sampled, not a per-cycle probability (the cycle counts beside it give that).
double upper_bound(long k, long n) {
  if (n <= 0) return NAN;
  const double z = 1.6449, p = static_cast<double>(k) / static_cast<double>(n), nn = static_cast<double>(n);
  const double centre = p + z * z / (2 * nn), spread = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn));
  return std::min(1.0, (centre + spread) / (1 + z * z / nn));
}

}  // namespace

TruePoints::TruePoints(const CellScenario& cell, std::span<const KnownObject> known, const Config& config)
    : cell_(cell), config_(config), rng_(config.seed) {
  for (const SceneObject& o : cell.objects) {
    bool is_known = false;
    for (const KnownObject& k : known) is_known = is_known || k.name == o.name();
    sampled_object_.push_back(!is_known);
  }
}

void TruePoints::add(double t, const Engine& engine, const CycleReport& r) {
  ++cycles_;
  // A cycle unsafe for another reason than a collision stops the robot whatever its obstacles
  // (it may not have fused at all): nothing of it can be missed.
  if (r.reason != UnsafeReason::none && r.reason != UnsafeReason::collision) {
    ++stopped_;
    return;
  }
  const ConvexPolytope& space = engine.surveilled_space();
  long missed = 0, unexplained_here = 0;
  for (size_t j = 0; j < cell_.objects.size(); ++j) {
    if (!sampled_object_[j]) continue;
    const SceneObject& o = cell_.objects[j];
    Tally& tally = per_object_[o.name()];
    int part_index = -1;
    for (const PlacedShape& part : o.primitives(t)) {
      ++part_index;
      points_.clear();
      part.shape.sample_interior(rng_, config_.points_per_part, points_);
      for (const Vec3& p_P : points_) {
        const Vec3 p = part.X_WP * p_P;
        if (!space.contains(p, -1e-6)) continue;  // strictly inside S: what the engine answers for
        ++tally.sampled;
        ++sampled_;
        bool covered = false;
        for (const FusedObject& f : r.fused_objects)
          if (f.polytope.bounds().contains(p) && f.polytope.contains(p, 1e-6)) {
            covered = true;
            break;
          }
        if (covered) continue;
        ++tally.outside;
        ++outside_;
        ++missed;
        if (engine.explained(p)) continue;
        ++tally.unexplained;
        ++unexplained_;
        ++unexplained_here;
        unexplained_safe_ += r.safe;
        if (first_.object.empty()) first_ = {o.name(), part_index, t, p, part.signed_distance(p), r.safe};
      }
    }
  }
  cycles_with_miss_ += missed > 0;
  safe_cycles_with_miss_ += missed > 0 && r.safe;
  outside_safe_ += r.safe ? missed : 0;
  cycles_unexplained_ += unexplained_here > 0;
  safe_cycles_unexplained_ += unexplained_here > 0 && r.safe;
}

void TruePoints::print(std::FILE* out) const {
  auto rate = [](long k, long n) { return n ? static_cast<double>(k) / static_cast<double>(n) : NAN; };
  std::fprintf(out,
               "\ntrue points  %ld sampled in S (%d per part of every unknown object per cycle) in %d cycles; %d more "
               "cycles unsafe for another reason than a collision not sampled (they stop the robot)\n",
               sampled_, config_.points_per_part, cycles_ - stopped_, stopped_);
  std::fprintf(out, "  outside every fused object: %ld (rate %.3g, 95 %% upper bound %.3g); %ld in safe cycles; in %d cycles, %d of them safe\n",
               outside_, rate(outside_, sampled_), upper_bound(outside_, sampled_), outside_safe_,
               cycles_with_miss_, safe_cycles_with_miss_);
  std::fprintf(out,
               "  of them not explained by the known bodies: %ld (rate %.3g, 95 %% upper bound %.3g); %ld in safe cycles; "
               "in %d cycles, %d of them safe\n",
               unexplained_, rate(unexplained_, sampled_), upper_bound(unexplained_, sampled_), unexplained_safe_,
               cycles_unexplained_, safe_cycles_unexplained_);
  if (!first_.object.empty())
    std::fprintf(out, "  first not explained: t = %.4g s (%s cycle), %s part %d, point (%.3f, %.3f, %.3f), %.3f m inside the part\n",
                 first_.t, first_.safe ? "safe" : "unsafe", first_.object.c_str(), first_.part, first_.p.x, first_.p.y,
                 first_.p.z, -first_.depth);
  for (const auto& [name, tally] : per_object_)
    if (tally.sampled > 0)
      std::fprintf(out, "  %-12s %9ld sampled, %6ld outside, %6ld not explained\n", name.c_str(), tally.sampled,
                   tally.outside, tally.unexplained);
}

}  // namespace cellwatch::tools
