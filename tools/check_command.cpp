// cellwatch check CELL.yaml: commissioning. Lists every configuration problem at once (exit 2),
// then the warnings of tools/cell_check.h with their numbers and fixes.
#include <cstdio>
#include <memory>
#include <string>

#include "engine/engine.h"
#include "engine/scenario.h"
#include "sensors/config_error.h"
#include "tools/cell_check.h"
#include "tools/command_line.h"

namespace cellwatch::tools {

namespace {

struct CheckArgs {
  std::string scenario;
  int cycles = 5;
  int frames = 4;
};

void check(const CheckArgs& a) {
  const Scenario sc = load_scenario(a.scenario);  // throws every problem of the file at once
  std::unique_ptr<Engine> engine;
  try {
    engine = std::make_unique<Engine>(sc.engine);
  } catch (const ConfigError& e) {
    throw ConfigError(a.scenario + ": " + e.what());
  }
  std::printf("cellwatch check %s: the configuration is valid; %zu sensor%s, robot %s\n", a.scenario.c_str(),
              sc.cell.sensors.size(), sc.cell.sensors.size() == 1 ? "" : "s",
              sc.robot ? sc.robot->model->name().c_str() : "none");
  const CellCheck result(sc, *engine, CellCheck::Options{.sample_frames = a.frames, .timed_cycles = a.cycles});
  result.print_warnings(stdout);
  std::printf("%zu warning%s\n", result.warnings().size(), result.warnings().size() == 1 ? "" : "s");
}

}  // namespace

void add_check_command(CommandLine& app) {
  auto args = std::make_shared<CheckArgs>();
  Command cmd = app.add_command(
      "check",
      "Commissioning: validate a scenario (every problem at once), then warn with numbers and the fix about what will "
      "cost safe cycles: pixels without a reading, a clip box in a surface's noise band, zones outside S, a small S, "
      "non-square pixels, the cycle time against run.rate_hz.");
  cmd.add_option("scenario", args->scenario, "Scenario YAML file").required().check(Check::existing_file());
  cmd.add_option("--cycles", args->cycles, "Cycles timed for the cycle-time estimate (default 5, 0: none)")
      .check(Check::range(0, 1000));
  cmd.add_option("--frames", args->frames, "Frames over the run at which the cell is looked at (default 4)")
      .check(Check::range(1, 1000));
  cmd.callback([args] { check(*args); });
}

}  // namespace cellwatch::tools
