// The `cellwatch` command line as the verbs declare it: sub-commands, their options and checks,
// without CLI11. tools/command_line.cpp is the one file that includes CLI11, whose header-only
// code costs every file including it ~8 s of compile (README, "Test").
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace cellwatch::tools {

// What an option's value must be; checked while parsing, a bad value is a usage error naming it.
class Check {
 public:
  static Check existing_file();
  static Check existing_directory();
  static Check existing_path();  // a file or a directory
  static Check non_negative();
  static Check positive();
  static Check range(int lo, int hi);  // lo <= value <= hi
  static Check member(std::vector<std::string> names);

 private:
  friend class Option;
  enum class Kind { existing_file, existing_directory, existing_path, non_negative, positive, range, member };
  explicit Check(Kind kind) : kind_(kind) {}
  Kind kind_;
  int lo_ = 0, hi_ = 0;
  std::vector<std::string> names_;
};

// An option or positional argument of a command; its setters return it, to chain.
class Option {
 public:
  Option& required();
  Option& check(const Check& check);
  Option& show_default();       // the variable's value at declaration is shown in the help
  Option& delimiter(char c);    // a list in one argument: --q=0.5,1
  Option& expected(int count);  // exactly this many values

 private:
  friend class Command;
  explicit Option(CLI::Option* option) : option_(option) {}
  CLI::Option* option_;
};

// A sub-command. Names starting with "-" are options, others positional; the values are written
// into the variables given, which must outlive the parse (the verbs keep them in a shared_ptr).
class Command {
 public:
  Option add_option(const std::string& name, std::string& value, const std::string& help);
  Option add_option(const std::string& name, int& value, const std::string& help);
  Option add_option(const std::string& name, long& value, const std::string& help);
  Option add_option(const std::string& name, double& value, const std::string& help);
  Option add_option(const std::string& name, std::vector<double>& value, const std::string& help);
  Option add_flag(const std::string& name, bool& value, const std::string& help);
  // What the command does, run after a successful parse.
  void callback(std::function<void()> run);

 private:
  friend class CommandLine;
  explicit Command(CLI::App* app) : app_(app) {}
  CLI::App* app_;
};

// The application: exactly one sub-command per invocation.
class CommandLine {
 public:
  explicit CommandLine(const std::string& description);
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  Command add_command(const std::string& name, const std::string& help);

  // Parses and runs the chosen command. A usage error or --help prints as CLI11 does and returns
  // its exit status; the command's own exceptions propagate.
  int run(int argc, char** argv);

 private:
  std::unique_ptr<CLI::App> app_;
};

}  // namespace cellwatch::tools
