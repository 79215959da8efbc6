// Progress of a long command on a terminal: "cycle 312/1500, 41.2 per s, 29 s left", redrawn on
// one stderr line at most a few times a second and erased at the end; silent when stderr is not a
// terminal (logs, pipes, tests) or CELLWATCH_NO_PROGRESS is set.
#pragma once

#include <chrono>
#include <string>

namespace cellwatch::tools {

class Progress {
 public:
  // `what`: the unit ("cycle", "frame"); `total` <= 0 when unknown (no time left then).
  Progress(std::string what, long total);
  ~Progress();  // erases the line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `done` units are done.
  void update(long done);
  // Erases the line (before a summary is printed).
  void finish();

 private:
  std::string what_;
  long total_;
  bool enabled_;
  bool drawn_ = false;
  long first_done_ = -1;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace cellwatch::tools
