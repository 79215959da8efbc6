#include "robot/model_library.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "robot/dh_model.h"
#include "robot/urdf_model.h"
#include "sensors/config_error.h"

namespace cellwatch {

namespace fs = std::filesystem;

namespace {

struct UrdfBuiltin {
  const char* name;
  const char* file;  // relative to the data directory
};
constexpr UrdfBuiltin kUrdfBuiltins[] = {
    {"rx160", "robots/staubli_rx160/rx160.urdf"},
    {"ur5e", "robots/ur5e/ur5e.urdf"},
    {"ur10e", "robots/ur10e/ur10e.urdf"},
};

bool holds_robots(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "robots", ec);
}

}  // namespace

std::string data_directory() {
  if (const char* env = std::getenv("CELLWATCH_DATA_DIR"); env && *env) {
    if (!holds_robots(env)) throw ConfigError(std::string("CELLWATCH_DATA_DIR=") + env + ": no robots/ directory there");
    return env;
  }
  std::error_code ec;
  // The binary holding this code (the installed shared library, wherever its prefix was put, or
  // the program it is linked into): share/cellwatch/data under its directory's first ancestors.
  static const char anchor = 0;
  Dl_info info{};
  if (dladdr(&anchor, &info) && info.dli_fname) {
    fs::path dir = fs::weakly_canonical(info.dli_fname, ec).parent_path();
    for (int up = 0; !ec && up < 3 && !dir.empty(); ++up, dir = dir.parent_path())
      if (holds_robots(dir / "share" / "cellwatch" / "data")) return (dir / "share" / "cellwatch" / "data").string();
  }
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path prefix = exe.parent_path().parent_path();
    for (const fs::path& dir : {prefix / "share" / "cellwatch" / "data", prefix / "data"})
      if (holds_robots(dir)) return dir.string();
  }
  if (holds_robots(CELLWATCH_DATA_DIR_DEFAULT)) return CELLWATCH_DATA_DIR_DEFAULT;
  throw ConfigError("cannot find cellwatch's data directory (robots/): set CELLWATCH_DATA_DIR");
}

std::vector<std::string> builtin_robot_names() {
  std::vector<std::string> names{"rx130"};
  for (const UrdfBuiltin& b : kUrdfBuiltins) names.push_back(b.name);
  return names;
}

RobotModel load_builtin_robot(const std::string& name) {
  if (name == "rx130") return build_dh_model(rx130_dh_table(), "builtin:rx130");
  for (const UrdfBuiltin& b : kUrdfBuiltins)
    if (name == b.name) return load_urdf((fs::path(data_directory()) / b.file).string());
  std::string known;
  for (const std::string& n : builtin_robot_names()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("unknown builtin robot '" + name + "' (builtin robots: " + known + ")");
}

RobotModel load_robot_model(const std::string& spec) {
  const std::string prefix = "builtin:";
  if (spec.rfind(prefix, 0) == 0) return load_builtin_robot(spec.substr(prefix.size()));
  return load_urdf(spec);
}

}  // namespace cellwatch
