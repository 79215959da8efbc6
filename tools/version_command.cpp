#include <cstdio>

#include "tools/command_line.h"

namespace cellwatch::tools {

void add_version_command(CommandLine& app) {
  Command cmd = app.add_command("version", "Print the cellwatch version");
  cmd.callback([] { std::printf("cellwatch %s\n", CELLWATCH_VERSION); });
}

}  // namespace cellwatch::tools
