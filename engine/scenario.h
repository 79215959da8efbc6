// A scenario file end to end: the cell, sensors, objects and run (sensors/cell_scenario.h), the
// robot (robot/robot_config.h) and the `engine` section (this file) → an EngineConfig.
//
// engine:                          # every key optional
//   noise_sigmas: 3                # noise margin = noise_sigmas x sigma(r) of each sensor's noise
//   noise_margin: [0.03, 0.015]    # or explicit for every sensor: metres [+ metres per metre]
//   match_sigmas: 3                # known margin = noise margin + match_sigmas x sigma(r) + calibration_error
//   calibration_error: 0.01        # metres
//   known_margin: [0.08, 0.03]     # or explicit
//   filters: {mean: false, flying_pixels: false, speck_pixels: 4}
//   segmentation: {depth_jump: 0.1, depth_jump_per_m: 0.02}
//   footprint: {dilate: true, slope: 1.0}
//   reduce_points: true
//   invalid_pixels: occupied       # occupied | empty (empty is UNSAFE: dropouts hide objects)
//   max_frame_age: 0.1             # s
//   merge_fragments: true          # pieces of one unknown object differing only in known members: one object
//   voxel_size: 0.05               # m, the voxel layer beside the hulls (0: off)
//   max_clips: 20000               # fusion's work bound per cycle (clip operations; covers beyond)
//   threads: 0                     # 0: every core
//   known_tolerance: 1.0e-6        # m
//   known_objects: [conveyor]      # static objects (by name) suppressed like the robot: not obstacles
//   static_link_zones: false       # zones also for robot links no joint moves (the base)
//   swept_zones: true              # zones cover the motion between lookahead samples (false: samples only)
//   sweep_tolerance: 0.01          # m: swept zones use links inflated by safety_margin + this
//   integrity: {enabled: true, learn_frames: 5, blinded_fraction: 0.5, mismatch_pixels: 8,
//               mismatch_fraction: 0.005, shift_gain: 6, shift_fraction: 0.002, stride: 1,
//               reference_sigmas: 3}
//                                  # camera integrity (engine/camera_integrity.h); `integrity: false` turns it off;
//                                  # reference_sigmas: the moved test's tolerance in sigmas, whatever noise_sigmas
//                                  # (halved by the mean filter like the noise margin; an explicit noise_margin is used as given)
//   known_extent: 0.4              # m: known volumes are cut to within this of their bodies (inf: not)
//   velocity: {stop_distance: 0.05, full_speed_distance: 1.5, max_scale_rate: 2.0, max_speed: 2.0,
//              human_speed: 1.6, reaction_time: 0.1, stopping_time: 0.3, braking_deceleration: 2.5,
//              intrusion_distance: 0.1, human_uncertainty: 0.0, robot_uncertainty: 0.02}
// With the mean filter the noise sigma counts as halved (a mean over at least 4 valid pixels).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "engine/engine.h"
#include "robot/robot_config.h"
#include "sensors/cell_scenario.h"

namespace cellwatch {

struct Scenario {
  CellScenario cell;
  std::optional<RobotConfig> robot;
  EngineConfig engine;
};

// Throws ConfigError naming the file, key and value.
Scenario load_scenario(const std::string& path);
// The engine configuration of a loaded cell and robot (parses cell.engine).
EngineConfig make_engine_config(const CellScenario& cell, const std::optional<RobotConfig>& robot);
// The engine of a scenario with `threads` workers (-1: the scenario's) and, with `dump`, the known
// volumes in its reports (the command line's --threads and --dump, the Python bindings'
// arguments); a configuration error names `file`.
std::unique_ptr<Engine> make_engine(Scenario& sc, const std::string& file, int threads, bool dump);

}  // namespace cellwatch
