// Runs the cellwatch binary under test (CELLWATCH_BINARY) with arguments; stdout and stderr
// together, the exit status in `status`.
#pragma once

#include <cstdio>
#include <string>

namespace cellwatch::testing {

inline std::string cellwatch_cli(const std::string& args, int& status) {
  const std::string cmd = std::string(CELLWATCH_BINARY) + " " + args + " 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  status = p ? pclose(p) : -1;
  return out;
}

}  // namespace cellwatch::testing
