// The verbs of the `cellwatch` command; each lives in its own <verb>_command.cpp and declares its
// sub-command, options and callback on the command line (tools/command_line.h).
#pragma once

namespace cellwatch::tools {

class CommandLine;

// One entry per verb; main() calls every one of them.
using AddCommand = void (*)(CommandLine& app);
extern const AddCommand kCommands[];
extern const int kCommandCount;

}  // namespace cellwatch::tools
