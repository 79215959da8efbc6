#include "tools/progress.h"

#include <cstdio>
#include <cstdlib>

#include <unistd.h>

namespace cellwatch::tools {

Progress::Progress(std::string what, long total)
    : what_(std::move(what)),
      total_(total),
      enabled_(::isatty(STDERR_FILENO) && !std::getenv("CELLWATCH_NO_PROGRESS")),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() { finish(); }

void Progress::finish() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

void Progress::update(long done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (first_done_ < 0) {  // the rate from the first unit on, not from the set-up before it
    first_done_ = done;
    start_ = last_ = now;
    return;
  }
  if (now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double s = std::chrono::duration<double>(now - start_).count();
  const double rate = s > 0 ? static_cast<double>(done - first_done_) / s : 0;
  if (total_ > 0 && rate > 0)
    std::fprintf(stderr, "\r\033[K%s %ld/%ld, %.1f per s, %.0f s left", what_.c_str(), done, total_, rate,
                 static_cast<double>(total_ - done) / rate);
  else
    std::fprintf(stderr, "\r\033[K%s %ld, %.1f per s", what_.c_str(), done, rate);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace cellwatch::tools
