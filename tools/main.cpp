// cellwatch: run a cell scenario, render sensors, inspect robots, benchmark.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "sensors/config_error.h"
#include "tools/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"cellwatch: multi-depth-camera collision detection for robot workcells"};
  app.require_subcommand(1);
  for (int i = 0; i < cellwatch::tools::kCommandCount; ++i) cellwatch::tools::kCommands[i](app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const cellwatch::ConfigError& e) {
    std::fprintf(stderr, "cellwatch: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cellwatch: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
