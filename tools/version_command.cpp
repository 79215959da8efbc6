#include <CLI/CLI.hpp>

#include <cstdio>

namespace cellwatch::tools {

void add_version_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "Print the cellwatch version");
  cmd->callback([] { std::printf("cellwatch %s\n", CELLWATCH_VERSION); });
}

}  // namespace cellwatch::tools
