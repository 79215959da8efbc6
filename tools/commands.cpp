#include "tools/commands.h"

namespace cellwatch::tools {

// Add a verb: declare its add_<verb>_command here and list it in kCommands.
void add_run_command(CLI::App& app);
void add_picture_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_version_command(CLI::App& app);
void add_robot_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_record_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_serve_command(CLI::App& app);
void add_publish_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_explain_command(CLI::App& app);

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
};
const int kCommandCount = sizeof(kCommands) / sizeof(kCommands[0]);

}  // namespace cellwatch::tools
