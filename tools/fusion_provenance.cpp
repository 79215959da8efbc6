#include "tools/fusion_provenance.h"

#include <algorithm>

namespace cellwatch::tools {

namespace {

const char* const kKindNames[] = {"surface", "hidden", "near-known", "known"};
// Fused objects by ground truth; explained robot pieces apart.
enum Truth { truth_object, truth_pseudo, truth_robot, truth_explained, truth_count };
const char* const kTruthNames[] = {"object", "pseudo", "robot", "explained"};
constexpr int kMixes = 1 << FusionProvenance::kind_count;

}  // namespace

FusionProvenance::FusionProvenance(std::vector<std::string> object_names) : names_(std::move(object_names)) {}

void FusionProvenance::add(const Engine& engine, const CycleReport& r, std::span<const IdImage> ids,
                           std::span<const GroundTruth::Kind> kinds) {
  const int n = static_cast<int>(engine.sensors().size());
  if (cycles_ == 0) {
    sensors_ = n;
    hulls_.assign(n * kind_count, 0);
    object_hulls_.assign(source_count() * n, 0);
    fused_.assign(truth_count * kMixes, 0);
    fused_source_.assign(truth_count * source_count(), 0);
    fused_sensor_kind_.assign(n * kind_count, 0);
    tried_.assign(n, 0);
    survived_.assign(n, 0);
    kind_.resize(n);
    source_.resize(n);
  }
  ++cycles_;
  const int objects = static_cast<int>(names_.size());
  const int robot = objects, nothing = objects + 1;
  for (int i = 0; i < n; ++i) {
    const auto hulls = engine.hulls(i);
    const auto labels = engine.labels(i);
    const auto near = engine.near_depth(i);
    const int w = engine.sensors()[i].width();
    const size_t k = static_cast<size_t>(engine.pool(i));
    const bool truth = ids[i].pixels.size() == labels.size() * k * k;  // a truth image of this sensor's frames
    const int count = static_cast<int>(hulls.size());
    kind_[i].assign(count, surface);
    source_[i].assign(count, nothing);
    votes_.assign(static_cast<size_t>(count) * source_count(), 0);
    for (size_t p = 0; p < labels.size(); ++p) {
      const int h = labels[p] - 1;
      if (h < 0 || h >= count) continue;
      if (hulls[h].link >= 0) kind_[i][h] = known;
      else if (near[p] == 0) kind_[i][h] = hidden;
      if (!truth) continue;
      // A pooled sensor's pixel is a k x k block of the truth image: each of its pixels votes.
      const size_t bu = (p % static_cast<size_t>(w)) * k, bv = (p / static_cast<size_t>(w)) * k;
      for (size_t y = bv; y < bv + k; ++y)
        for (size_t x = bu; x < bu + k; ++x) {
          const int id = ids[i].pixels[y * static_cast<size_t>(w) * k + x];
          ++votes_[static_cast<size_t>(h) * source_count() + (id < 0 ? nothing : std::min(id, robot))];
        }
    }
    // A measured segment touching a known segment in the image (4-neighbours).
    for (size_t p = 0; p < labels.size(); ++p) {
      const int h = labels[p] - 1;
      if (h < 0 || h >= count || kind_[i][h] != surface) continue;
      const size_t u = p % w;
      const size_t neighbours[] = {u > 0 ? p - 1 : p, u + 1 < static_cast<size_t>(w) ? p + 1 : p,
                                   p >= static_cast<size_t>(w) ? p - w : p, p + w < labels.size() ? p + w : p};
      for (const size_t q : neighbours) {
        const int g = labels[q] - 1;
        if (g >= 0 && g < count && hulls[g].link >= 0) kind_[i][h] = near_known;
      }
    }
    for (int h = 0; h < count; ++h) {
      const int* v = &votes_[static_cast<size_t>(h) * source_count()];
      source_[i][h] = static_cast<int>(std::max_element(v, v + source_count()) - v);
      hulls_[i * kind_count + kind_[i][h]] += 1;
      object_hulls_[source_[i][h] * n + i] += 1;
    }
  }
  for (size_t j = 0; j < r.fused_objects.size(); ++j) {
    const FusedObject& o = r.fused_objects[j];
    int truth = truth_pseudo;
    if (j < r.robot_piece.size() && r.robot_piece[j]) truth = truth_explained;
    else if (j < kinds.size()) truth = kinds[j] == GroundTruth::Kind::object ? truth_object
                                       : kinds[j] == GroundTruth::Kind::robot ? truth_robot : truth_pseudo;
    int mix = 0;
    std::fill(votes_.begin(), votes_.begin() + source_count(), 0);
    for (int i = 0; i < n; ++i) {
      const int h = o.tuple[i];
      if (h < 0) continue;  // a cover: not intersected with this sensor
      mix |= 1 << kind_[i][h];
      ++votes_[source_[i][h]];
      if (truth != truth_explained) fused_sensor_kind_[i * kind_count + kind_[i][h]] += 1;
    }
    fused_[truth * kMixes + mix] += 1;
    const int dominant = static_cast<int>(std::max_element(votes_.begin(), votes_.begin() + source_count()) - votes_.begin());
    fused_source_[truth * source_count() + dominant] += 1;
  }
  for (size_t l = 0; l < r.fusion_tried.size() && static_cast<int>(l) < n; ++l) {
    tried_[l] += r.fusion_tried[l];
    survived_[l] += r.fusion_survived[l];
  }
  covers_ += r.fusion_covers;
  known_covers_ += r.fusion_known_covers;
  clips_ += r.fusion_clips;
}

void FusionProvenance::print(std::FILE* out) const {
  if (cycles_ == 0) return;
  const double c = static_cast<double>(cycles_);
  const int n = sensors_;
  auto source_name = [&](int s) -> std::string {
    return s < static_cast<int>(names_.size()) ? names_[s] : s == static_cast<int>(names_.size()) ? "robot" : "(none)";
  };
  std::fprintf(out, "\nfusion provenance, mean per cycle over %ld cycles\n", cycles_);
  std::fprintf(out, "  hulls per sensor by segment kind:\n    %-8s", "sensor");
  for (const char* k : kKindNames) std::fprintf(out, " %10s", k);
  std::fprintf(out, "\n");
  for (int i = 0; i < n; ++i) {
    std::fprintf(out, "    %-8d", i);
    for (int k = 0; k < kind_count; ++k) std::fprintf(out, " %10.1f", hulls_[i * kind_count + k] / c);
    std::fprintf(out, "\n");
  }
  std::fprintf(out, "  hulls per sensor by the true object most of their pixels show:\n");
  for (int s = 0; s < source_count(); ++s) {
    double total = 0;
    for (int i = 0; i < n; ++i) total += object_hulls_[s * n + i];
    if (total == 0) continue;
    std::fprintf(out, "    %-14s", source_name(s).c_str());
    for (int i = 0; i < n; ++i) std::fprintf(out, " %6.1f", object_hulls_[s * n + i] / c);
    std::fprintf(out, "\n");
  }
  std::fprintf(out, "  search per level (sensor order by hull count): intersections tried -> non-empty\n   ");
  for (int l = 0; l < n; ++l) std::fprintf(out, " %.0f->%.0f", tried_[l] / c, survived_[l] / c);
  std::fprintf(out, "\n  clips %.0f, covers %.2f (all-known %.2f)\n", clips_ / c, covers_ / c, known_covers_ / c);
  std::fprintf(out, "  fused objects by ground truth and member kinds (S surface, H hidden, N near-known, K known):\n");
  for (int t = 0; t < truth_count; ++t)
    for (int m = 0; m < kMixes; ++m) {
      if (fused_[t * kMixes + m] == 0) continue;
      const std::string mix = std::string(m & 1 ? "S" : "") + (m & 2 ? "H" : "") + (m & 4 ? "N" : "") + (m & 8 ? "K" : "");
      std::fprintf(out, "    %-10s %-5s %8.2f\n", kTruthNames[t], mix.empty() ? "-" : mix.c_str(), fused_[t * kMixes + m] / c);
    }
  std::fprintf(out, "  fused objects by ground truth and the source most of their members show:\n");
  for (int t = 0; t < truth_count; ++t)
    for (int s = 0; s < source_count(); ++s) {
      const double v = fused_source_[t * source_count() + s];
      if (v > 0) std::fprintf(out, "    %-10s %-14s %8.2f\n", kTruthNames[t], source_name(s).c_str(), v / c);
    }
  std::fprintf(out, "  members of unexplained fused objects per sensor by kind:\n");
  for (int i = 0; i < n; ++i) {
    std::fprintf(out, "    %-8d", i);
    for (int k = 0; k < kind_count; ++k) std::fprintf(out, " %10.1f", fused_sensor_kind_[i * kind_count + k] / c);
    std::fprintf(out, "\n");
  }
}

}  // namespace cellwatch::tools
