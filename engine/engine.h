// cellwatch's public façade: one surveillance cycle per call, as in DESIGN.md's table —
//   A  every sensor's depth image → shadow hulls (per sensor, in parallel) → fused objects,
//   B  the robot's virtual depth images at q_now → known volumes,
//   C  safety zones (inflated links at q_now and the lookahead) against the fused objects,
//   out  minimum distance, first collision, velocity limit.
// No third-party type appears here (Embree, qhull, libccd and TBB stay behind the pimpl).
// Construction validates everything and throws ConfigError; process() never throws and, once
// warmed up, reuses its buffers (see README "Allocation" for what is measured).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "engine/collision_check.h"
#include "engine/cycle_report.h"
#include "engine/fusion.h"
#include "engine/sensor_stage.h"
#include "engine/velocity_limit.h"
#include "kernels/aabb.h"
#include "kernels/pose.h"
#include "sensors/sensor.h"

namespace cellwatch {

class RobotModel;

struct EngineConfig {
  std::vector<Sensor::Config> sensors;
  // Per sensor (same order); a single entry applies to every sensor.
  std::vector<SensorStage::Config> sensor_stages{SensorStage::Config{}};
  Aabb clip_box;  // metres, world frame; S = clip box ∩ every sensor's frustum

  // The robot (optional: without one there are no known volumes and no safety zones).
  // The known margins (per sensor, SensorStage::Config) must stay below safety_margin over the
  // clip box, so that nothing can approach the robot inside a known volume unseen.
  std::shared_ptr<const RobotModel> robot;
  Pose X_WB;                   // robot base in the world
  double safety_margin = 0.1;  // m added around every link for the safety zones

  double max_frame_age = 0.1;  // s: frames older (or newer) than the cycle time by more are stale
  int threads = 0;             // worker threads for the per-sensor stage; 0: all cores

  Fusion::Config fusion;
  CollisionCheck::Config collision;
  VelocityLimit::Config velocity;
};

// One sensor's frame: depth in the sensor's convention (metres, NaN or 0 invalid), row-major,
// the sensor's resolution. An empty span means the frame is missing.
struct SensorFrame {
  std::span<const float> depth;
  double timestamp = 0;  // s, same clock as CycleInput::time
};

struct CycleInput {
  double time = 0;                         // s
  std::span<const SensorFrame> frames;     // one per sensor, in configuration order
  std::span<const double> q_now;           // the robot's joint values now (robot dof)
  std::span<const double> lookahead;       // K future configurations, flat: K x dof values
};

class Engine {
 public:
  explicit Engine(EngineConfig config);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // One cycle. The report (and the geometry it points to) stays valid until the next call.
  const CycleReport& process(const CycleInput& input);

  const EngineConfig& config() const;
  std::span<const Sensor> sensors() const;
  const ConvexPolytope& surveilled_space() const;
  const Aabb& surveilled_bounds() const;
  // The last cycle's per-sensor intermediate images (for pictures): the real pass's labels.
  std::span<const std::int32_t> labels(int sensor) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cellwatch
