// cellwatch analyze REPORT.jsonl|SCENARIO.yaml --out DIR: the offline analysis of a run — pseudo-
// objects per cycle, heat maps, stops by cause, the paper's Fig. 5 — is the Python package's
// `cellwatch.analyze` (numpy, matplotlib); this verb runs it as `python3 -m cellwatch.analyze` with
// the package found beside this executable (the build tree's or the install's) and the interpreter
// its extension was built for, and names what is missing before any work.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensors/config_error.h"
#include "tools/command_line.h"

namespace cellwatch::tools {

namespace {

namespace fs = std::filesystem;

struct AnalyzeArgs {
  std::string input, out, scenario;
  int frames = -1, start = -1;  // -1: not given
};

const char kNeeds[] =
    "cellwatch analyze needs Python 3 with numpy and matplotlib and the cellwatch Python package (Debian: apt-get "
    "install python3 python3-numpy python3-matplotlib; the package is built with -DCELLWATCH_BUILD_PYTHON=ON)";

bool executable(const fs::path& p) { return fs::is_regular_file(p) && access(p.c_str(), X_OK) == 0; }

// $CELLWATCH_PYTHON, else the interpreter the package's extension was built for (when it is still
// there: another python3 may not load the extension), else python3 on PATH.
std::string find_python() {
  if (const char* p = std::getenv("CELLWATCH_PYTHON"); p && *p) {
    if (!executable(p)) throw std::runtime_error(std::string(kNeeds) + ": CELLWATCH_PYTHON=" + p + " is not an executable");
    return p;
  }
#ifdef CELLWATCH_PYTHON_EXECUTABLE
  if (executable(CELLWATCH_PYTHON_EXECUTABLE)) return CELLWATCH_PYTHON_EXECUTABLE;
#endif
  const char* path = std::getenv("PATH");
  for (std::string rest = path ? path : ""; !rest.empty();) {
    const size_t colon = rest.find(':');
    const fs::path candidate = fs::path(rest.substr(0, colon).empty() ? "." : rest.substr(0, colon)) / "python3";
    if (executable(candidate)) return candidate.string();
    rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
  }
  throw std::runtime_error(std::string(kNeeds) + ": there is no python3 on PATH");
}

// The directory holding the package `cellwatch` beside this executable: <build>/python from
// <build>/tools, <prefix>/lib/python3/dist-packages from <prefix>/bin; "" when neither has it.
std::string find_package_dir(const fs::path& self) {
  for (const char* relative : {CELLWATCH_PYTHON_BUILD_DIR, CELLWATCH_PYTHON_INSTALL_DIR}) {
    const fs::path dir = self.parent_path() / relative;
    if (fs::is_regular_file(dir / "cellwatch" / "analyze.py")) return fs::canonical(dir).string();
  }
  return "";
}

// Runs argv[0] (a path) with argv; its stdout into `out` when given, else this process's.
int spawn(const std::vector<std::string>& args, std::string* out = nullptr) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int fd[2] = {-1, -1};
  if (out && pipe(fd) != 0) throw std::runtime_error(std::string("analyze: pipe: ") + std::strerror(errno));
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("analyze: fork: ") + std::strerror(errno));
  if (pid == 0) {
    if (out) {
      dup2(fd[1], STDOUT_FILENO);
      close(fd[0]);
      close(fd[1]);
    }
    execv(argv[0], argv.data());
    std::fprintf(stderr, "cellwatch: error: analyze: cannot run %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  if (out) {
    close(fd[1]);
    char buf[4096];
    for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) != 0;) {
      if (n > 0) out->append(buf, static_cast<size_t>(n));
      else if (errno != EINTR) break;
    }
    close(fd[0]);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("analyze: waitpid: ") + std::strerror(errno));
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// What of numpy, matplotlib and the package `cellwatch` the interpreter cannot find (without
// importing them: a few tens of milliseconds).
const char kProbe[] =
    "import importlib.util as u\n"
    "print(' '.join(m for m in ('numpy', 'matplotlib', 'cellwatch') if u.find_spec(m) is None))\n";

bool is_scenario(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

void analyze(const AnalyzeArgs& a) {
  const bool scenario_input = is_scenario(a.input);
  if (!scenario_input && (a.frames >= 0 || a.start >= 0))
    throw ConfigError("--frames, --start: they choose the frames of a scenario to run; " + a.input +
                      " is a report (a scenario is a .yaml file)");
  if (scenario_input && !a.scenario.empty())
    throw ConfigError("--scenario: " + a.input + " is a scenario already (--scenario gives a report's cell layout)");

  const std::string python = find_python();
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const std::string package = find_package_dir(self);
  const char* old_path = std::getenv("PYTHONPATH");
  if (package.empty() && !(old_path && *old_path))
    throw std::runtime_error(std::string(kNeeds) + ": the package is not beside " + self.string() + " (" +
                             (self.parent_path() / CELLWATCH_PYTHON_BUILD_DIR).lexically_normal().string() + " or " +
                             (self.parent_path() / CELLWATCH_PYTHON_INSTALL_DIR).lexically_normal().string() +
                             "), and PYTHONPATH is not set");
  if (!package.empty())
    setenv("PYTHONPATH", (old_path && *old_path ? package + ":" + old_path : package).c_str(), 1);
  setenv("CELLWATCH_EXE", self.c_str(), 1);  // a scenario is run by this same cellwatch

  std::string missing;
  if (spawn({python, "-c", kProbe}, &missing) != 0)
    throw std::runtime_error(std::string(kNeeds) + ": " + python + " does not run");
  while (!missing.empty() && (missing.back() == '\n' || missing.back() == ' ')) missing.pop_back();
  for (size_t at = 0; (at = missing.find(' ', at)) != std::string::npos; at += 2) missing.replace(at, 1, ", ");
  if (!missing.empty()) {
    std::string where = package.empty() ? std::string(" (PYTHONPATH ") + (old_path ? old_path : "") + ")" : " (" + package + ")";
    throw std::runtime_error(std::string(kNeeds) + ": " + python + " finds no " + missing +
                             (missing.find("cellwatch") != std::string::npos ? where : ""));
  }

  std::vector<std::string> args{python, "-m", "cellwatch.analyze"};
  if (scenario_input) {
    args.insert(args.end(), {"--scenario", a.input});
    if (a.frames >= 0) args.insert(args.end(), {"--frames", std::to_string(a.frames)});
    if (a.start >= 0) args.insert(args.end(), {"--start", std::to_string(a.start)});
  } else {
    args.push_back(a.input);
    if (!a.scenario.empty()) args.insert(args.end(), {"--scenario", a.scenario});
  }
  args.insert(args.end(), {"--out", a.out});
  if (const int status = spawn(args); status != 0)
    throw std::runtime_error("analyze: python3 -m cellwatch.analyze ended with exit status " + std::to_string(status));
}

}  // namespace

void add_analyze_command(CommandLine& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  Command cmd = app.add_command(
      "analyze",
      "Analyse a run offline (Python: numpy, matplotlib): pseudo-objects per cycle and their volume, top and side "
      "heat maps of where pseudo-objects and stops occurred, stops by cause, the sensors behind the pseudo-objects, "
      "the paper's Fig. 5 (stage times, minimum and true distance over time); writes PNGs and one self-contained "
      "index.html. The input is a report of `cellwatch run ... --dump`, or a scenario (.yaml), run here with --dump.");
  cmd.add_option("input", args->input, "Report (JSON Lines, written with --dump) or scenario YAML file")
      .required()
      .check(Check::existing_file());
  cmd.add_option("--out", args->out, "Directory of the PNGs and index.html (created)").required();
  cmd.add_option("--scenario", args->scenario, "With a report: its scenario, whose cell layout is drawn under the heat maps")
      .check(Check::existing_file());
  cmd.add_option("--frames", args->frames, "With a scenario: frames to run (default: the scenario's run.frames)")
      .check(Check::positive());
  cmd.add_option("--start", args->start, "With a scenario: first frame to run (default 0)").check(Check::non_negative());
  cmd.callback([args] { analyze(*args); });
}

}  // namespace cellwatch::tools
