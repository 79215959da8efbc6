// The one exception type of cellwatch: a configuration or input file is wrong. Thrown at load time
// only, never on the per-cycle path; the message names the file, the key (or sensor) and the bad
// value, e.g. "cell.yaml: sensors[1].fov_deg: expected 2 numbers, got [40]".
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace cellwatch {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Collects the errors of independent parts of a file (each sensor, each object, each section), so
// that a loader reports every problem at once: one ConfigError whose message has one line each.
class ConfigErrors {
 public:
  // Runs `read`; a ConfigError it throws is kept (its lines, once each) and false returned.
  template <class F>
  bool collect(F&& read) {
    try {
      read();
      return true;
    } catch (const ConfigError& e) {
      add(e.what());
      return false;
    }
  }
  void add(const std::string& message) {
    size_t start = 0;
    while (start <= message.size()) {
      const size_t end = std::min(message.find('\n', start), message.size());
      const std::string line = message.substr(start, end - start);
      bool seen = line.empty();
      for (const std::string& m : messages_) seen = seen || m == line;
      if (!seen) messages_.push_back(line);
      start = end + 1;
    }
  }
  bool empty() const { return messages_.empty(); }
  const std::vector<std::string>& messages() const { return messages_; }
  // Throws one ConfigError listing every message, one per line (nothing when there is none).
  void throw_if_any() const {
    if (messages_.empty()) return;
    std::string all;
    for (const std::string& m : messages_) all += (all.empty() ? "" : "\n") + m;
    throw ConfigError(all);
  }

 private:
  std::vector<std::string> messages_;
};

}  // namespace cellwatch
