// `cellwatch check CELL.yaml`: commissioning. After the loader has listed every configuration
// problem, this looks at the cell in simulation and warns, with numbers and the fix, about what
// will cost safe cycles:
//  - pixels without a reading at the robot's typical configurations (beyond range, nearer than
//    the minimum range, no return), where they lie in the image, and how many of their rays cross
//    the robot's working region (every such ray is occupied: the robot stops);
//  - a clip-box face inside the noise band of a surface a sensor measures (a speck field);
//  - safety zones reaching outside S (obstacles there are never seen);
//  - S much smaller than the clip box (which sensor cuts it);
//  - non-square pixels; the expected cycle time against run.rate_hz (a few timed cycles).
// `cellwatch run` prints the same warnings at its start (without the timed cycles).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/scenario.h"

namespace cellwatch {
class CellSimulation;
class SimulatedRobot;
}  // namespace cellwatch

namespace cellwatch::tools {

struct CellWarning {
  std::string check;   // "no_reading", "noise_band", "zones_outside", "small_space", "pixels", "cycle_time"
  int sensor = -1;     // the sensor it is about (-1: the cell)
  std::string text;    // what is wrong, with numbers
  std::string fix;     // what to change, naming the keys as the loader does
};

class CellCheck {
 public:
  struct Options {
    int sample_frames = 4;   // frames over the run at which the cell is rendered (noise-free)
    int timed_cycles = 5;    // cycles timed for the cycle-time estimate (0: none)
    double min_share = 0.001;  // no-reading pixels below this share of an image are not warned about
    int min_pixels = 10;     // nor fewer pixels than this (noise band, no reading)
    double space_share = 0.5;  // warn when S holds less than this share of the clip box
  };

  // `engine` must be built from `scenario`.
  CellCheck(const Scenario& scenario, Engine& engine, const Options& options);

  const std::vector<CellWarning>& warnings() const { return warnings_; }
  // Facts that are not warnings (cycle time, the safety margin each sensor needs).
  const std::vector<std::string>& notes() const { return notes_; }
  void print_warnings(std::FILE* out) const;

 private:
  void check_readings(CellSimulation& sim);
  void check_noise_band(CellSimulation& sim);
  void check_zones();
  void check_space();
  void check_pixels();
  void check_cycle_time(CellSimulation& sim, const SimulatedRobot* robot);

  const Scenario& sc_;
  Engine& engine_;
  Options options_;
  Aabb working_;  // the box around the robot's zones over the trajectory (empty without a robot)
  std::vector<CellWarning> warnings_;
  std::vector<std::string> notes_;
};

}  // namespace cellwatch::tools
