// The JSON Lines report of DESIGN.md: one object per cycle.
#pragma once

#include <array>
#include <span>
#include <string>

#include "engine/cycle_report.h"

namespace cellwatch {

class Engine;

struct ReportExtra {
  const char* key;
  double value;  // written as null when not finite
};

// Ground truth of the explained objects (simulation): "object", "pseudo" or "robot"; null: unknown.
struct ReportTruth {
  const char* collision = nullptr;
  const char* closest = nullptr;
  // Per fused object, its class ("object", "pseudo", ...): the dump's `class` (empty: none).
  std::span<const char* const> objects;
};

// A top-level string (e.g. the stop cause a tool decided); written as null when value is null.
struct ReportLabel {
  const char* key;
  const char* value;
};

// Where a dump's meshes go instead of the line (tools/geometry_file.h: the binary side file). Each
// call stores one array and returns the id the line refers to it by.
class MeshSink {
 public:
  virtual ~MeshSink() = default;
  virtual long vertices(std::span<const Vec3> v) = 0;
  virtual long faces(std::span<const std::array<int, 3>> f) = 0;
};

// One line (no trailing newline). `collision` and `closest` carry `explain`: per sensor the
// segment behind the object, its kind, pixel counts by cause and pixel box, and with `truth` what
// the object holds. With `dump`, also every fused object, known volume and safety
// zone as {"vertices": [[x,y,z],...], "faces": [[i,j,k],...]} in the world frame, and the
// closest pair's points ("closest_points": [zone point, object point], null without one). `extra`
// adds top-level numbers (e.g. ground-truth statistics of a simulation), `labels` top-level strings.
// With dump and `cell`, also the cell's fixed geometry under "cell" (what a viewer needs once: the
// clip box, S, every sensor's name, pose, resolution, range and frustum), meant for a report's
// first line. With `geometry`, every mesh's "vertices" and "faces" are the ids `geometry` returns
// for them instead of the arrays.
std::string to_json_line(const CycleReport& report, bool dump, std::span<const ReportExtra> extra = {},
                         const ReportTruth* truth = nullptr, std::span<const ReportLabel> labels = {},
                         const Engine* cell = nullptr, MeshSink* geometry = nullptr);

}  // namespace cellwatch
