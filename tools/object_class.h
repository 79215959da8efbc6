// What a fused object is, one classification for every command (`run`'s summary and report,
// `picture`'s colours, `explain`'s words, the report's dump that `cellwatch analyze` reads):
//  - robot_piece: wholly inside a known volume (the robot itself): no obstacle;
//  - true_object: holds a true object (ground truth);
//  - pseudo: an obstacle with nothing inside (space no sensor sees, the paper's Fig. 2);
//  - robot_adjacent: an obstacle holding only the robot (measured pixels beside the robot's that
//    were not recognised as it): a leftover, an obstacle, and not a pseudo-object;
//  - unknown: an obstacle without ground truth (real or a pseudo-object).
#pragma once

#include <span>
#include <vector>

#include "engine/cycle_report.h"
#include "engine/ground_truth.h"

namespace cellwatch::tools {

enum class ObjectClass { true_object, pseudo, robot_adjacent, robot_piece, unknown };

// The report's names: "object", "pseudo", "robot_adjacent", "robot_piece", "unknown".
const char* to_string(ObjectClass c);

// Per fused object of `r`; `kinds`: GroundTruth::classify's answer for them (empty: no truth).
void classify_objects(const CycleReport& r, std::span<const GroundTruth::Kind> kinds, std::vector<ObjectClass>& out);

struct ObjectCounts {
  int true_objects = 0, pseudo = 0, robot_adjacent = 0, robot_pieces = 0, unknown = 0;
  int obstacles() const { return true_objects + pseudo + robot_adjacent + unknown; }
};
ObjectCounts count_objects(std::span<const ObjectClass> classes);

}  // namespace cellwatch::tools
