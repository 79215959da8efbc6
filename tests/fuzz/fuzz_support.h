// Shared by the libFuzzer harnesses (tests/fuzz/*_fuzz.cpp): the parsers read files, so each input
// is written to a scratch directory of this process first; the documented error (ConfigError) is
// the expected outcome of a bad input, anything else escaping a harness is a bug that libFuzzer
// (or the corpus replay) reports: a crash, a sanitizer report, std::terminate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "sensors/config_error.h"

namespace cellwatch {
struct CycleReport;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace cellwatch::fuzz {

// This process's scratch directory (under $TMPDIR or /tmp, created on first use, removed at exit).
const std::string& scratch_dir();
// Writes `bytes` to scratch_dir()/name (subfolders created) and returns the path.
std::string write_scratch(const std::string& name, std::string_view bytes);
inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}
// The source tree (CELLWATCH_SOURCE_DIR, else the one this was built from): the robots' data.
std::string source_dir();

// Runs `parse`; a ConfigError is a correct answer to a bad input and is swallowed.
template <class F>
void expect_config_error(F&& parse) {
  try {
    parse();
  } catch (const ConfigError&) {
  }
}

// The report's promises whatever the input (traps otherwise): safe exactly when there is no
// reason; a safe cycle has no collision and a distance >= 0; an unsafe one says why and stops
// the robot; the speed limit is a fraction in [0, 1].
void check_report(const CycleReport& report);

// Reads fixed-size values off the front of a fuzz input (zero once it is used up).
class InputReader {
 public:
  InputReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  size_t remaining() const { return empty() ? 0 : size_ - pos_; }
  uint8_t byte();
  uint32_t u32();
  // A float that is special most of the time: NaN, ±inf, negative, denormal, huge, ±0, exactly
  // the range bounds, raw bits, or an ordinary value in [lo, hi].
  float special_float(float lo, float hi);
  // The same for a double (a joint value or a time).
  double special_double(double lo, double hi);

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace cellwatch::fuzz
