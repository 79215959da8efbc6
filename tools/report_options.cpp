#include "tools/report_options.h"

namespace cellwatch::tools {

void add_report_options(Command& cmd, ReportOptions& options, const std::string& config) {
  cmd.add_option("--report", options.report, "Write the JSON Lines report here");
  cmd.add_flag("--dump", options.dump,
               "Add every fused object, known volume and safety zone to the report, their vertices and faces in the "
               "geometry file beside it (REPORT.geom)");
  cmd.add_option("--threads", options.threads,
                 "Worker threads for the per-sensor stage (default: the " + config + "'s, 0 = all cores)")
      .check(Check::non_negative());
}

}  // namespace cellwatch::tools
