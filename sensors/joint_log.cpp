#include "sensors/joint_log.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "sensors/config_error.h"
#include "sensors/number_text.h"

namespace cellwatch {

namespace {

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const size_t a = cell.find_first_not_of(" \t\r");
    const size_t b = cell.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? std::string() : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

JointLogWriter::JointLogWriter(const std::string& path, std::span<const std::string> joint_names)
    : path_(path), joints_(joint_names.size()) {
  std::ofstream out(path, std::ios::trunc);
  out << "# cellwatch joint states: time in s, then each joint's value (rad or m), columns by joint name\n";
  out << "time";
  for (const std::string& n : joint_names) out << ',' << n;
  out << '\n';
  if (!out) throw ConfigError(path + ": cannot write file");
}

void JointLogWriter::write(double time, std::span<const double> q) {
  if (q.size() != joints_)
    throw ConfigError(path_ + ": sample at " + number_text(time) + " s has " + std::to_string(q.size()) +
                      " values for " + std::to_string(joints_) + " joints");
  if (!std::isfinite(time) || time <= last_time_)
    throw ConfigError(path_ + ": sample time " + exact_number_text(time) + " is not finite or not above the previous");
  std::ofstream out(path_, std::ios::app);
  out << exact_number_text(time);
  for (const double v : q) out << ',' << exact_number_text(v);
  out << '\n';
  if (!out) throw ConfigError(path_ + ": write failed");
  last_time_ = time;
}

JointLog JointLog::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  JointLog log;
  log.path_ = path;
  std::string line;
  int line_no = 0;
  bool header = false;
  auto fail = [&](const std::string& what) { throw ConfigError(path + ": line " + std::to_string(line_no) + ": " + what); };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    const std::vector<std::string> cells = split_commas(line);
    if (!header) {
      if (cells.size() < 2 || cells[0] != "time") fail("expected the header time,<joint name>,..., got '" + line + "'");
      std::set<std::string> seen;
      for (size_t c = 1; c < cells.size(); ++c) {
        if (cells[c].empty()) fail("empty joint name in column " + std::to_string(c + 1));
        if (!seen.insert(cells[c]).second) fail("joint '" + cells[c] + "' appears twice");
        log.names_.push_back(cells[c]);
      }
      header = true;
      continue;
    }
    if (cells.size() != log.names_.size() + 1)
      fail("expected " + std::to_string(log.names_.size() + 1) + " values, got " + std::to_string(cells.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        fail((c == 0 ? std::string("time") : "joint '" + log.names_[c - 1] + "'") + ": expected a finite number, got '" +
             cells[c] + "'");
      if (c == 0) {
        if (!log.times_.empty() && v <= log.times_.back())
          fail("times must increase, got " + cells[c] + " after " + number_text(log.times_.back()));
        log.times_.push_back(v);
      } else {
        log.values_.push_back(v);
      }
    }
  }
  if (!header) throw ConfigError(path + ": no header line time,<joint name>,...");
  return log;
}

JointLog::JointLog(std::string source, std::vector<std::string> joint_names)
    : path_(std::move(source)), names_(std::move(joint_names)) {}

bool JointLog::add(double t, std::span<const double> values) {
  if (!std::isfinite(t) || (!times_.empty() && t <= times_.back()) || values.size() != names_.size()) return false;
  for (const double v : values)
    if (!std::isfinite(v)) return false;
  times_.push_back(t);
  values_.insert(values_.end(), values.begin(), values.end());
  return true;
}

std::vector<int> JointLog::columns_for(std::span<const std::string> model_joints) const {
  std::vector<int> columns;
  for (const std::string& name : model_joints) {
    const auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end()) throw ConfigError(path_ + ": no column for the robot's joint '" + name + "'");
    columns.push_back(static_cast<int>(it - names_.begin()));
  }
  return columns;
}

double JointLog::sample(double t, std::span<const int> columns, std::span<double> q) const {
  // The latest sample at or before t.
  const auto after = std::upper_bound(times_.begin(), times_.end(), t);
  if (after == times_.begin() || !std::isfinite(t)) return NAN;
  const size_t k = static_cast<size_t>(after - times_.begin()) - 1;
  const size_t n = names_.size();
  const double* a = values_.data() + k * n;
  if (after == times_.end() || times_[k] == t) {
    for (size_t j = 0; j < columns.size(); ++j) q[j] = a[columns[j]];
  } else {
    const double* b = a + n;
    const double s = (t - times_[k]) / (times_[k + 1] - times_[k]);
    for (size_t j = 0; j < columns.size(); ++j) q[j] = a[columns[j]] + s * (b[columns[j]] - a[columns[j]]);
  }
  return times_[k];
}

}  // namespace cellwatch
