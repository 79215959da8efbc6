// The message of the ConfigError a piece of code throws, for tests of error messages.
#pragma once

#include <string>

#include "sensors/config_error.h"

namespace cellwatch::testing {

// The message of the ConfigError that `f` throws ("" if it does not throw).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace cellwatch::testing
