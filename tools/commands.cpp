#include "tools/commands.h"

namespace cellwatch::tools {

// Add a verb: declare its add_<verb>_command here and list it in kCommands.
void add_run_command(CommandLine& app);
void add_picture_command(CommandLine& app);
void add_render_command(CommandLine& app);
void add_version_command(CommandLine& app);
void add_robot_command(CommandLine& app);
void add_check_command(CommandLine& app);
void add_record_command(CommandLine& app);
void add_replay_command(CommandLine& app);
void add_serve_command(CommandLine& app);
void add_publish_command(CommandLine& app);
void add_view_command(CommandLine& app);
void add_explain_command(CommandLine& app);
void add_analyze_command(CommandLine& app);

const AddCommand kCommands[] = {
    add_run_command,
    add_picture_command,
    add_render_command,
    add_version_command,
    add_robot_command,
    add_check_command,
    add_record_command,
    add_replay_command,
    add_serve_command,
    add_publish_command,
    add_view_command,
    add_explain_command,
    add_analyze_command,
};
const int kCommandCount = sizeof(kCommands) / sizeof(kCommands[0]);

}  // namespace cellwatch::tools
