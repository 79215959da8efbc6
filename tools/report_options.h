// The options of the verbs that run the cycle and write its report (`run`, `replay`, `serve`),
// declared in one place: --report, --dump and --threads mean the same in each.
#pragma once

#include <string>

#include "tools/command_line.h"

namespace cellwatch::tools {

struct ReportOptions {
  std::string report;  // JSON Lines file ("" = none)
  bool dump = false;   // the geometry too (the report's geometry file)
  int threads = -1;    // per-sensor worker threads (-1: the cell file's, 0: every core)
};

// `config` names the file whose engine section gives the default thread count ("scenario", "cell").
void add_report_options(Command& cmd, ReportOptions& options, const std::string& config);

}  // namespace cellwatch::tools
