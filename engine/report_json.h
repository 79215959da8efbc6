// The JSON Lines report of DESIGN.md: one object per cycle.
#pragma once

#include <span>
#include <string>

#include "engine/cycle_report.h"

namespace cellwatch {

struct ReportExtra {
  const char* key;
  double value;  // written as null when not finite
};

// One line (no trailing newline). With `dump`, also every fused object, known volume and safety
// zone as {"vertices": [[x,y,z],...], "faces": [[i,j,k],...]} in the world frame. `extra` adds
// top-level numbers (e.g. ground-truth statistics of a simulation).
std::string to_json_line(const CycleReport& report, bool dump, std::span<const ReportExtra> extra = {});

}  // namespace cellwatch
