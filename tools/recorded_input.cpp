#include "tools/recorded_input.h"

#include <algorithm>
#include <cmath>

#include "sensors/number_text.h"
#include "tools/recording.h"

namespace cellwatch::tools {

bool joint_state_at(const JointLog& log, std::span<const int> columns, double t, double max_age, std::span<double> q,
                    std::string& problem) {
  const double sampled = log.sample(t, columns, q);
  if (std::isnan(sampled))
    problem = "joint state: " + log.path() + " has no sample at or before t = " + number_text(t) + " s";
  else if (t - sampled > max_age)
    problem = "joint state: latest sample at " + number_text(sampled) + " s is more than " + number_text(max_age) +
              " s before the cycle time " + number_text(t);
  else
    return true;
  return false;
}

RecordedInput::RecordedInput(const FrameSet& set, const JointLog* joints, const RobotConfig* robot, Config config)
    : set_(set), joints_(joints), robot_(robot), config_(std::move(config)) {
  const size_t n = config_.sensors.size();
  latest_.assign(n, -1);
  loaded_.assign(n, -1);
  depth_.resize(n);
  status_.assign(n, FrameStatus::missing);
  problem_.resize(n);
  frames_.resize(n);
  if (robot_) {
    columns_ = joints_->columns_for(robot_joint_names(*robot_->model));
    q_.resize(static_cast<size_t>(robot_->model->dof()));
  }
}

const CycleInput& RecordedInput::at(double t) {
  // Every sensor's latest frame not newer than the cycle.
  for (; next_frame_ < set_.frame_count() && set_.time(next_frame_) <= t; ++next_frame_)
    for (size_t i = 0; i < latest_.size(); ++i)
      if (set_.holds(next_frame_, config_.sensors[i])) latest_[i] = next_frame_;
  for (size_t i = 0; i < latest_.size(); ++i) {
    const std::string& name = set_.sensors()[static_cast<size_t>(config_.sensors[i])].name();
    if (latest_[i] < 0) {
      status_[i] = FrameStatus::missing;
      problem_[i] = "sensor " + name + ": no frame recorded at or before t = " + number_text(t) + " s";
    } else if (latest_[i] != loaded_[i]) {
      status_[i] = set_.read(latest_[i], config_.sensors[i], depth_[i], &problem_[i]);
      if (status_[i] != FrameStatus::ok) problem_[i] = "sensor " + name + ": " + problem_[i];
    }
    loaded_[i] = latest_[i];
    frames_[i] = status_[i] == FrameStatus::ok ? SensorFrame{depth_[i].pixels, set_.time(latest_[i])} : SensorFrame{};
  }
  input_ = {t, frames_, {}, {}};
  joint_problem_.clear();
  if (!robot_) return input_;

  if (joint_state_at(*joints_, columns_, t, config_.max_frame_age, q_, joint_problem_)) input_.q_now = q_;
  if (config_.log_lookahead) {
    // Offline the future is known: the log's later samples (held after its last one).
    const Lookahead& la = robot_->lookahead;
    lookahead_.resize(la.count, robot_->model->dof());
    for (int k = 0; k < la.count; ++k)
      if (std::isnan(joints_->sample(t + (k + 1) * la.dt, columns_, lookahead_[k])))
        std::copy(q_.begin(), q_.end(), lookahead_[k].begin());
  } else {
    robot_->trajectory.lookahead(t, robot_->lookahead, lookahead_);
  }
  if (lookahead_.count() > 0)
    input_.lookahead = std::span<const double>(lookahead_[0].data(), static_cast<size_t>(lookahead_.count() * lookahead_.dof()));
  return input_;
}

const CycleReport& explain_input(const CycleReport& r, std::span<const FrameStatus> status,
                                 std::span<const std::string> problem, const std::string& joint_problem,
                                 CycleReport& scratch) {
  const int bad = r.reason_sensor;
  const bool frame = r.reason == UnsafeReason::frame_missing && bad >= 0 && status[static_cast<size_t>(bad)] != FrameStatus::ok;
  const bool joints = r.reason == UnsafeReason::joint_state && !joint_problem.empty();
  if (!frame && !joints) return r;
  scratch = r;  // copy-assignment reuses the buffers of the last explained cycle
  if (frame) {
    scratch.reason_text = problem[static_cast<size_t>(bad)];
    if (status[static_cast<size_t>(bad)] == FrameStatus::wrong_size) scratch.reason = UnsafeReason::frame_size;
  } else {
    scratch.reason_text = joint_problem;
  }
  return scratch;
}

const CycleReport& RecordedInput::explain(const CycleReport& r) {
  return explain_input(r, status_, problem_, joint_problem_, explained_);
}

}  // namespace cellwatch::tools
