// The JSON Lines report of DESIGN.md: one object per cycle.
#pragma once

#include <string>

#include "engine/cycle_report.h"

namespace cellwatch {

// One line (no trailing newline). With `dump`, also every fused object, known volume and safety
// zone as {"vertices": [[x,y,z],...], "faces": [[i,j,k],...]} in the world frame.
std::string to_json_line(const CycleReport& report, bool dump);

}  // namespace cellwatch
