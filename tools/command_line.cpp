#include "tools/command_line.h"

#include <CLI/CLI.hpp>

#include <utility>

namespace cellwatch::tools {

Check Check::existing_file() { return Check(Kind::existing_file); }
Check Check::existing_directory() { return Check(Kind::existing_directory); }
Check Check::existing_path() { return Check(Kind::existing_path); }
Check Check::non_negative() { return Check(Kind::non_negative); }
Check Check::positive() { return Check(Kind::positive); }

Check Check::range(int lo, int hi) {
  Check c(Kind::range);
  c.lo_ = lo;
  c.hi_ = hi;
  return c;
}

Check Check::member(std::vector<std::string> names) {
  Check c(Kind::member);
  c.names_ = std::move(names);
  return c;
}

Option& Option::required() {
  option_->required();
  return *this;
}

Option& Option::check(const Check& c) {
  switch (c.kind_) {
    case Check::Kind::existing_file: option_->check(CLI::ExistingFile); break;
    case Check::Kind::existing_directory: option_->check(CLI::ExistingDirectory); break;
    case Check::Kind::existing_path: option_->check(CLI::ExistingPath); break;
    case Check::Kind::non_negative: option_->check(CLI::NonNegativeNumber); break;
    case Check::Kind::positive: option_->check(CLI::PositiveNumber); break;
    case Check::Kind::range: option_->check(CLI::Range(c.lo_, c.hi_)); break;
    case Check::Kind::member: option_->check(CLI::IsMember(c.names_)); break;
  }
  return *this;
}

Option& Option::show_default() {
  option_->capture_default_str();
  return *this;
}

Option& Option::delimiter(char c) {
  option_->delimiter(c);
  return *this;
}

Option& Option::expected(int count) {
  option_->expected(count);
  return *this;
}

Option Command::add_option(const std::string& name, std::string& value, const std::string& help) {
  return Option(app_->add_option(name, value, help));
}
Option Command::add_option(const std::string& name, int& value, const std::string& help) {
  return Option(app_->add_option(name, value, help));
}
Option Command::add_option(const std::string& name, long& value, const std::string& help) {
  return Option(app_->add_option(name, value, help));
}
Option Command::add_option(const std::string& name, double& value, const std::string& help) {
  return Option(app_->add_option(name, value, help));
}
Option Command::add_option(const std::string& name, std::vector<double>& value, const std::string& help) {
  return Option(app_->add_option(name, value, help));
}
Option Command::add_flag(const std::string& name, bool& value, const std::string& help) {
  return Option(app_->add_flag(name, value, help));
}

void Command::callback(std::function<void()> run) { app_->callback(std::move(run)); }

CommandLine::CommandLine(const std::string& description) : app_(std::make_unique<CLI::App>(description)) {
  app_->require_subcommand(1);
}

CommandLine::~CommandLine() = default;

Command CommandLine::add_command(const std::string& name, const std::string& help) {
  return Command(app_->add_subcommand(name, help));
}

int CommandLine::run(int argc, char** argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app_->exit(e);
  }
  return 0;
}

}  // namespace cellwatch::tools
