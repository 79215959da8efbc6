// Recorded ground truth beside a frame set, for analysing a replay as a simulated run is
// analysed (pseudo-objects, true distances): every object's parts and their world poses per frame.
//
//   DIR/ground_truth.yaml   the objects and their parts' shapes (in the part frame, sensors/shape.h):
//     format: cellwatch-ground-truth-1
//     objects:
//       - {name: table, parts: [{box: [sx, sy, sz]}]}
//       - {name: worker, parts: [{capsule: [radius, length]}, ...]}   # also sphere: r,
//                                              # cylinder: [radius, height], mesh: {vertices, triangles}
//   DIR/ground_truth.csv    one line per frame: frame,time, then per part (objects in order, parts in
//                           order) X_WP as 12 numbers: the rotation row by row, then the position
#pragma once

#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "kernels/pose.h"
#include "sensors/scene_object.h"
#include "sensors/shape.h"

namespace cellwatch {

struct RecordedObject {
  std::string name;
  std::vector<Shape> parts;
};

class TruthLogWriter {
 public:
  // Writes DIR/ground_truth.yaml and starts DIR/ground_truth.csv. Throws ConfigError on I/O failure.
  TruthLogWriter(const std::string& dir, std::span<const SceneObject> objects);
  // The objects' part poses at time t (exact: 17 significant digits).
  void write(int frame, double time);

 private:
  std::string csv_path_;
  std::span<const SceneObject> objects_;
  std::ofstream csv_;
  std::vector<Pose> poses_;
};

// Removes DIR's ground-truth files, if any.
void remove_truth_log(const std::string& dir);

class TruthLog {
 public:
  // Whether DIR holds a recorded ground truth.
  static bool exists(const std::string& dir);
  // Reads both files; throws ConfigError naming the file, key or line and value.
  static TruthLog load(const std::string& dir);

  const std::vector<RecordedObject>& objects() const { return objects_; }
  // The recorded frame with this number, -1 when there is none.
  int find_frame(int frame) const;
  // Part poses of recorded line k, objects in order and their parts in order.
  std::span<const Pose> poses(int k) const;

 private:
  std::vector<RecordedObject> objects_;
  std::vector<int> frames_;
  std::vector<Pose> poses_;  // line-major
  size_t parts_ = 0;
};

}  // namespace cellwatch
