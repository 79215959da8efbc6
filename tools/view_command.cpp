// cellwatch view REPORT.jsonl --out run.html: a dumped run as one self-contained page that plays
// it back in 3-D (tools/viewer_page.h).
#include <cstdio>
#include <memory>
#include <string>

#include "tools/command_line.h"
#include "tools/viewer_page.h"

namespace cellwatch::tools {

namespace {

struct ViewArgs {
  std::string report, out;
  ViewerPage::Config page;
};

void view(const ViewArgs& a) {
  const ViewerPage::Written w = ViewerPage(a.page).write(a.report, a.out);
  std::printf("cellwatch view %s: %d cycle%s%s%s -> %s (%.1f MB); open it in a browser (nothing is fetched)\n",
              a.report.c_str(), w.cycles, w.cycles == 1 ? "" : "s", w.truth ? ", ground truth" : "",
              w.cell ? "" : ", no cell geometry (clip box, S, sensors: the report's first line was not written by run, replay or serve with --dump)",
              a.out.c_str(), static_cast<double>(w.bytes) / 1e6);
}

}  // namespace

void add_view_command(CommandLine& app) {
  auto args = std::make_shared<ViewArgs>();
  Command cmd = app.add_command(
      "view", "Write one self-contained HTML page (three.js inside) that plays a dumped run back in 3-D: clip box, S, "
              "sensors and frusta, fused objects (pseudo-objects apart with ground truth), known volumes, safety zones, "
              "the closest pair; a timeline with the minimum distance and the velocity scale.");
  cmd.add_option("report", args->report, "Report of `cellwatch run ... --dump` (JSON Lines)").required().check(Check::existing_file());
  cmd.add_option("--out", args->out, "Output HTML file").required();
  cmd.add_option("--start", args->page.start, "First frame number shown").check(Check::non_negative());
  cmd.add_option("--frames", args->page.frames, "At most this many cycles from there (default: all)").check(Check::positive());
  cmd.add_option("--every", args->page.every, "Every n-th of those cycles (the page holds each cycle's geometry)")
      .check(Check::positive());
  cmd.callback([args] { view(*args); });
}

}  // namespace cellwatch::tools
