// The verbs of the `cellwatch` command; each lives in its own <verb>_command.cpp and registers its
// sub-command, options and callback on the application.
#pragma once

namespace CLI {
class App;
}

namespace cellwatch::tools {

// One entry per verb; main() calls every one of them.
using AddCommand = void (*)(CLI::App& app);
extern const AddCommand kCommands[];
extern const int kCommandCount;

}  // namespace cellwatch::tools
