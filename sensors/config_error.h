// The one exception type of cellwatch: a configuration or input file is wrong. Thrown at load time
// only, never on the per-cycle path; the message names the file, the key (or sensor) and the bad
// value, e.g. "cell.yaml: sensors[1].fov_deg: expected 2 numbers, got [40]".
#pragma once

#include <stdexcept>
#include <string>

namespace cellwatch {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cellwatch
