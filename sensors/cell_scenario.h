// Scenario files: one YAML file describes a cell run end to end (format: README "Scenario files"
// section). This loader reads the cell, sensors, objects and run sections and
// keeps the robot and engine sections as ConfigNodes for robot/ and engine/ to parse.
// Every error names the file, the key path and the bad value.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/aabb.h"
#include "sensors/config_error.h"
#include "sensors/config_node.h"
#include "sensors/live_topics.h"
#include "sensors/fault_schedule.h"
#include "sensors/noise_model.h"
#include "sensors/scene_object.h"
#include "sensors/sensor.h"

namespace cellwatch {

struct RunConfig {
  int frames = 1500;    // frames to simulate
  double rate_hz = 15;  // frame k is at time k / rate_hz
  uint64_t seed = 1;    // noise seed (sensors/noise_model.h)

  double frame_time(int k) const { return k / rate_hz; }
};

struct CellScenario {
  explicit CellScenario(const ConfigNode& root) : robot(root["robot"]), engine(root["engine"]) {}

  std::string path;                  // the scenario file
  Aabb clip_box;                     // cell.clip_box, world frame
  std::vector<Sensor> sensors;       // in file order
  std::vector<NoiseConfig> noise;    // per sensor (all zero: noise-free)
  std::vector<SceneObject> objects;  // object k has id k (file order)
  RunConfig run;
  LiveTopics live;                   // live input and output (serve, publish)
  FaultSchedule faults;  // the `faults:` section: for the simulation only, never the engine
  // Sections for other modules (exists() is false when the file has none). Their messages name
  // this file and the key path (e.g. "cell.yaml: robot.trajectory[2].q: ...").
  ConfigNode robot;
  ConfigNode engine;
};

// Throws ConfigError naming the file, key and value.
CellScenario load_cell_scenario(const std::string& path);
CellScenario parse_cell_scenario(const ConfigNode& root);
// The same, keeping every problem in `errors` and returning what could be read (for loaders that
// go on to the other sections and report everything at once).
CellScenario parse_cell_scenario(const ConfigNode& root, ConfigErrors& errors);

}  // namespace cellwatch
