// Recorded joint states: the robot controller's joint values over time, beside a frame set
// (DIR/joint_states.csv). Plain CSV so that any tool writes it:
//
//   # optional comment lines
//   time,joint_1,joint_2,...        header: "time", then one column per joint, by joint name
//   0,0.1,-0.5,...                  seconds, then radians (revolute) or metres (prismatic)
//
// Times strictly increase. Columns are matched to a robot model by name (extra joints, e.g. a
// gripper, are ignored; a missing one is an error).
#pragma once

#include <span>
#include <string>
#include <vector>

namespace cellwatch {

class JointLogWriter {
 public:
  // Creates (truncates) the file and writes the header. Throws ConfigError on I/O failure.
  JointLogWriter(const std::string& path, std::span<const std::string> joint_names);
  // One sample (17 significant digits: an exact round trip). Throws ConfigError for a wrong
  // value count, a time not above the previous one, or I/O failure.
  void write(double time, std::span<const double> q);

 private:
  std::string path_;
  size_t joints_;
  double last_time_ = -1e300;
};

class JointLog {
 public:
  // Reads and validates the file; throws ConfigError naming the file, line and value.
  static JointLog load(const std::string& path);
  // An empty log with these columns, filled by add() (a live joint-state stream; `source` names it
  // in messages, as path() does a file).
  JointLog(std::string source, std::vector<std::string> joint_names);
  // Appends a sample; false (nothing kept) when its time is not above the last one's, or not
  // finite, or the value count differs.
  bool add(double t, std::span<const double> values);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& joint_names() const { return names_; }
  int sample_count() const { return static_cast<int>(times_.size()); }
  double time(int k) const { return times_[static_cast<size_t>(k)]; }

  // Column order for a model's joints (names in the model's q order): columns[j] is the log column
  // of model joint j. Throws ConfigError naming the file and the first joint the log lacks.
  std::vector<int> columns_for(std::span<const std::string> model_joints) const;

  // The joint values at time t, in the order of `columns` (columns_for), linear between the
  // samples around t and held after the last one. Returns the time of the latest sample at or
  // before t (the state's age is t minus it), or NaN when t lies before the first sample (q is
  // then untouched). Never allocates.
  double sample(double t, std::span<const int> columns, std::span<double> q) const;

 private:
  JointLog() = default;
  std::string path_;
  std::vector<std::string> names_;
  std::vector<double> times_;
  std::vector<double> values_;  // sample-major: sample k, column c at k * names_.size() + c
};

}  // namespace cellwatch
