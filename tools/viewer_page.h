// `cellwatch view`: a dumped report (`cellwatch run ... --dump`, one JSON object per cycle with its
// geometry) turned into one self-contained HTML page that plays the run back in 3-D. The page holds
// three.js, the viewer script and the run's data (README "cellwatch view" lists its keys); nothing is
// fetched when it is opened.
#pragma once

#include <cstddef>
#include <string>

namespace cellwatch::tools {

class ViewerPage {
 public:
  struct Config {
    long start = 0;   // the first frame number shown (cycles of earlier frames are left out)
    int frames = -1;  // at most this many cycles from there (-1: to the end of the report)
    int every = 1;    // every n-th of those cycles (long runs: the page holds each cycle's geometry)
  };
  struct Written {
    int cycles = 0;          // cycles in the page
    std::size_t bytes = 0;   // size of the page
    bool cell = false;       // the report had the cell's geometry (clip box, S, sensors)
    bool truth = false;      // the report had ground truth (pseudo-objects coloured apart)
  };

  explicit ViewerPage(Config config);
  // Reads the report and writes the page. Throws ConfigError naming the file (and line, and key)
  // for a report that cannot be read, is not JSON Lines, has no geometry (not written with
  // --dump), holds a face whose index is outside its vertices, refers to a geometry file it does
  // not name or to a block that file does not hold, or has no cycle in the selection;
  // and when the page cannot be written.
  Written write(const std::string& report_path, const std::string& html_path) const;

 private:
  Config config_;
};

}  // namespace cellwatch::tools
