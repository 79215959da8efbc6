// `cellwatch run --fusion-stats`: where fusion's tuples and surviving fused objects come from.
// Per cycle, every shadow hull gets a kind from its segment (known: robot or known-object pixels;
// hidden: rays occupied from the box entry — dropouts, occluders in front of the box; near-known:
// a measured segment touching known pixels in the image; surface: any other measured segment) and
// the true object most of its pixels show (ground-truth ids). Fused objects are tallied by their
// ground-truth kind and their members' kinds and objects; the search's per-level tuple counts
// come from the report. Diagnostic only: the cycle never uses it.
#pragma once

#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/ground_truth.h"
#include "sensors/image.h"

namespace cellwatch::tools {

class FusionProvenance {
 public:
  enum Kind { surface, hidden, near_known, known, kind_count };

  // object_names: the scene's objects by id (ids beyond are robot links).
  explicit FusionProvenance(std::vector<std::string> object_names);

  // One cycle: the engine's hulls, labels and near depths of the cycle just run, its report, the
  // frame's ground-truth ids per sensor and the fused objects' ground-truth kinds.
  void add(const Engine& engine, const CycleReport& report, std::span<const IdImage> ids,
           std::span<const GroundTruth::Kind> kinds);
  void print(std::FILE* out) const;

 private:
  int source_count() const { return static_cast<int>(names_.size()) + 2; }  // objects, robot, nothing

  std::vector<std::string> names_;
  long cycles_ = 0;
  int sensors_ = 0;
  std::vector<double> hulls_;          // [sensor][kind]
  std::vector<double> object_hulls_;   // [source][sensor]
  std::vector<double> fused_;          // [truth kind][member mix]
  std::vector<double> fused_source_;   // [truth kind][dominant source]
  std::vector<double> fused_sensor_kind_;  // [sensor][kind]: members of non-robot fused objects
  std::vector<double> tried_, survived_;   // per level
  double covers_ = 0, known_covers_ = 0, clips_ = 0;
  // Scratch per cycle.
  std::vector<std::vector<int>> kind_, source_;  // per sensor, per hull
  std::vector<int> votes_;
};

}  // namespace cellwatch::tools
