// Numbers as text for messages and files.
#pragma once

#include <charconv>
#include <string>

namespace cellwatch {

// Appends x with up to `digits` significant digits, shortest form ("0.2", "1e-06", "nan"), exactly
// as an ostream with that precision writes it. Allocates only when `out` lacks the capacity, so a
// reserved message buffer (the cycle's reason text) stays allocation-free.
inline void append_number(std::string& out, double x, int digits = 10) {
  char text[32];  // %.17g of any double fits
  const auto end = std::to_chars(text, text + sizeof text, x, std::chars_format::general, digits).ptr;
  out.append(text, end);
}

// The same as a string: for error messages.
inline std::string number_text(double x, int digits = 10) {
  std::string s;
  append_number(s, x, digits);
  return s;
}

// 17 significant digits: parses back to the same double (calibration and index files).
inline std::string exact_number_text(double x) { return number_text(x, 17); }

}  // namespace cellwatch
