// cellwatch: run a cell scenario, render sensors, inspect robots, benchmark.
#include <cstdio>
#include <exception>

#include "sensors/config_error.h"
#include "tools/command_line.h"
#include "tools/commands.h"

int main(int argc, char** argv) {
  cellwatch::tools::CommandLine app{"cellwatch: multi-depth-camera collision detection for robot workcells"};
  for (int i = 0; i < cellwatch::tools::kCommandCount; ++i) cellwatch::tools::kCommands[i](app);
  try {
    return app.run(argc, argv);
  } catch (const cellwatch::ConfigError& e) {
    std::fprintf(stderr, "cellwatch: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cellwatch: error: %s\n", e.what());
    return 1;
  }
}
