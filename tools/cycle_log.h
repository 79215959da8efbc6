// What `cellwatch run` and `cellwatch replay` make of their cycles: the JSON Lines report, the
// ground-truth check of each cycle, and the summary a person reads. One place, so that a
// simulated run and a replay of its recording print and write the same things.
#pragma once

#include <chrono>
#include <cmath>
#include <optional>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/cycle_report.h"
#include "engine/engine.h"
#include "engine/ground_truth.h"
#include "engine/scenario.h"
#include "robot/robot_model.h"
#include "sensors/sensor.h"
#include "tools/geometry_file.h"
#include "tools/object_class.h"
#include "tools/progress.h"
#include "tools/stop_cause.h"

namespace cellwatch::tools {

using Clock = std::chrono::steady_clock;
inline double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// One cycle against ground truth (GroundTruth::set_time already called for the cycle).
struct TruthCheck {
  int pseudo = -1;             // pseudo-objects (ObjectClass::pseudo); -1: no truth
  int robot_adjacent = -1;     // obstacles holding only the robot (ObjectClass::robot_adjacent)
  double true_distance = NAN;  // zones to the nearest unknown object wholly in S
  // The colliding and the closest object's class (none: no such object or no truth).
  std::optional<ObjectClass> collision, closest;
  std::span<const ObjectClass> classes;  // per fused object (the caller's vector)
};
TruthCheck check_against_truth(const GroundTruth& truth, const CycleReport& r, std::vector<GroundTruth::Kind>& kinds,
                               std::vector<ObjectClass>& classes);

class CycleLog {
 public:
  struct Config {
    int cycles = 0;                 // planned, for the timeline's buckets
    bool ground_truth = false;      // the summary's pseudo and soundness lines, the report's keys
    int max_clips = 0;              // the fusion budget (printed beside the clips)
    double voxel_size = 0;          // 0: no voxel line
    std::string report;             // JSON Lines file ("" = none)
    bool dump = false;              // geometry: its meshes in the report's geometry file (geometry_path)
    const char* input = "simulation";  // what the input time measures ("simulation", "reading")
    std::span<const Sensor> sensors;   // for the stop explanations (must outlive the log)
    const RobotModel* robot = nullptr;  // names the links in them (null: indices)
    bool planned = true;               // `cycles` will come: the terminal's progress shows time left
    bool timing = true;  // false: the report's stage times are written as 0 (byte-comparable runs)
    const Engine* engine = nullptr;  // with dump: the cell's geometry on the report's first line
  };
  // Opens the report; throws ConfigError when it cannot be written.
  explicit CycleLog(Config config);

  // One cycle: its report, its input's frame number and time, the ms spent producing its input and
  // in the engine, and its ground-truth check (ignored unless Config::ground_truth).
  // Unsafe cycles are grouped by cause (StopCause), each cause with its first stop explained.
  void add(const CycleReport& r, long frame, double t, double input_ms, double engine_ms, const TruthCheck& truth);
  // The summary (after the last cycle); wall_s: the whole loop's wall-clock time.
  void print_summary(double wall_s, std::FILE* out);
  // "report: FILE (N lines)" and with dump its geometry file's name and size; nothing without a report.
  void print_report_file(std::FILE* out);
  int cycles() const { return added_; }

 private:
  struct CauseTally {  // unsafe cycles of one cause: how many, the first one's explanation and fix
    int cycles = 0;
    long first_frame = -1;
    StopExplanation first;
  };
  struct Bucket {  // one row of the timeline: a stretch of time
    double t0 = 0, t1 = 0;
    double min_distance = INFINITY;
    int cycles = 0, collisions = 0, unsafe = 0, pseudo = 0;
    double scale = 0;
  };
  Config config_;
  Progress progress_;
  std::vector<std::string> link_names_;
  std::ofstream report_;
  std::unique_ptr<GeometryFileWriter> geometry_;  // with dump and a report
  std::string geometry_name_;                     // its file name, on the report's first line
  bool cell_written_ = false;
  int added_ = 0;
  std::vector<double> engine_ms_, input_ms_, distances_;
  StageTimes stage_sum_;
  std::vector<CauseTally> causes_;
  std::vector<double> fused_counts_, robot_piece_counts_, pseudo_counts_, adjacent_counts_, clip_counts_, work_counts_;
  std::vector<const char*> class_names_;  // the report's per-object classes (reused)
  int cover_cycles_ = 0, known_cover_cycles_ = 0;
  long covers_ = 0, voxel_misses_ = 0;
  long fallback_groups_ = 0, fallback_tests_ = 0, fallback_pairs_ = 0;
  int fallback_cycles_ = 0;  // cycles with a fallback after fusion (groups, tests, pairs)
  double voxel_pruned_ = 0, voxels_marked_ = 0, grouped_ = 0;
  std::map<std::string, int> unsafe_reasons_;
  int safe_ = 0, collisions_ = 0, cycles_with_pseudo_ = 0, unsound_ = 0;
  long first_collision_ = -1;
  double first_collision_time_ = 0;
  std::string first_collision_text_;
  double scale_sum_ = 0;
  std::vector<Bucket> buckets_;
};

}  // namespace cellwatch::tools
