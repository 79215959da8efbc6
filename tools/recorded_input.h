// A recording as the engine's input, cycle by cycle: at a cycle time, every sensor's latest frame
// not newer than it (read once, reused while no newer one is recorded), the robot's joint state
// from the joint log and its lookahead. What the recording lacks — no frame yet, a missing,
// unreadable or wrongly sized image, no recent joint sample — reaches the engine as an empty frame
// or joint state (an unsafe cycle); explain() then names the file in the cycle's reason.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/cycle_report.h"
#include "engine/engine.h"
#include "robot/robot_config.h"
#include "sensors/frame_set.h"
#include "sensors/joint_log.h"

namespace cellwatch::tools {

// What an input lacked, in the reason of the cycle it made unsafe: `r` itself, or `scratch` (a
// copy of r) whose reason names the sensor's problem (status[i] not ok: the frame was empty for
// the engine) or the joint state's (non-empty joint_problem: the joint state was empty).
const CycleReport& explain_input(const CycleReport& r, std::span<const FrameStatus> status,
                                 std::span<const std::string> problem, const std::string& joint_problem,
                                 CycleReport& scratch);

// The joint values at t from `log` (columns: JointLog::columns_for) into q; false, with `problem`
// saying why, when the log has no sample at or before t or the latest is older than max_age.
bool joint_state_at(const JointLog& log, std::span<const int> columns, double t, double max_age, std::span<double> q,
                    std::string& problem);

class RecordedInput {
 public:
  struct Config {
    std::vector<int> sensors;   // the recording's sensor for each engine sensor (engine order)
    double max_frame_age = 0.1;  // s: the oldest joint sample a cycle accepts
    bool log_lookahead = false;  // lookahead from the log's later samples instead of the trajectory
  };
  // `set`, `joints` and `robot` must outlive this object; `joints` and `robot` are null without a
  // robot. Throws ConfigError when the log lacks one of the robot's joints.
  RecordedInput(const FrameSet& set, const JointLog* joints, const RobotConfig* robot, Config config);

  // The engine's input at time t; its views stay valid until the next call. Times must not
  // decrease from call to call.
  const CycleInput& at(double t);
  // `r` (the engine's answer to the last input), or a copy whose reason names what the recording
  // lacked when that is why the engine found the cycle unsafe.
  const CycleReport& explain(const CycleReport& r);

 private:
  const FrameSet& set_;
  const JointLog* joints_;
  const RobotConfig* robot_;
  Config config_;
  std::vector<int> columns_;
  int next_frame_ = 0;
  std::vector<int> latest_, loaded_;
  std::vector<DepthImage> depth_;
  std::vector<FrameStatus> status_;
  std::vector<std::string> problem_;
  std::vector<SensorFrame> frames_;
  std::vector<double> q_;
  JointConfigurations lookahead_;
  std::string joint_problem_;
  CycleInput input_;
  CycleReport explained_;
};

}  // namespace cellwatch::tools
