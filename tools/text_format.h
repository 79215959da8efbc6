// Numbers in messages people read: one helper for counts ("1,975") and one for lengths
// ("0.025 m"), so that every command prints them alike.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace cellwatch::tools {

// A count with thousands separators.
inline std::string count_text(long n) {
  std::string digits = std::to_string(n < 0 ? -n : n), out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return n < 0 ? "-" + out : out;
}

// Metres with up to 3 decimals, trailing zeros dropped ("7.5 m", "0.025 m"); "none" if not finite.
inline std::string metres_text(double m) {
  if (!std::isfinite(m)) return "none";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", m);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return (s == "-0" ? "0" : s) + " m";
}

// A share as a percentage with one decimal ("12.5 %").
inline std::string percent_text(double part, double whole) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", whole > 0 ? 100.0 * part / whole : 0.0);
  return buf;
}

}  // namespace cellwatch::tools
