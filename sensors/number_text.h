// Numbers as text for messages and files.
#pragma once

#include <sstream>
#include <string>

namespace cellwatch {

// Up to `digits` significant digits, shortest form ("0.2", "1e-06", "nan"): for error messages.
inline std::string number_text(double x, int digits = 10) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

// 17 significant digits: parses back to the same double (calibration and index files).
inline std::string exact_number_text(double x) { return number_text(x, 17); }

}  // namespace cellwatch
