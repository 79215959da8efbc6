// Where robot models come from: "builtin:<name>" (the RX130-like DH model, or a URDF shipped under
// data/robots/) or a URDF file of one's own.
#pragma once

#include <string>
#include <vector>

#include "robot/robot_model.h"

namespace cellwatch {

// The directory holding robots/<model>/...: $CELLWATCH_DATA_DIR when set; else share/cellwatch/data
// of the prefix the library (or the program linking it) is installed in; else share/cellwatch/data
// or data next to the executable's parent directory (installed or in-tree layouts); else the source
// tree's data/ compiled in. Throws ConfigError when none of them holds robots/.
std::string data_directory();

// "rx130", "rx160", "ur5e", "ur10e".
std::vector<std::string> builtin_robot_names();

// A builtin by its name (without "builtin:"). Throws ConfigError listing the builtin names.
RobotModel load_builtin_robot(const std::string& name);

// "builtin:<name>" or a URDF path. Throws ConfigError.
RobotModel load_robot_model(const std::string& spec);

}  // namespace cellwatch
