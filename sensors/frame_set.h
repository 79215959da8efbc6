// Recorded frame sets: one folder per sequence, written by a simulation or a recorder and read
// back for replay.
//
//   DIR/frames.yaml            index: format, sensor names, one {frame, time} line per frame
//   DIR/<sensor>.yaml          calibration of each sensor (sensors/calibration.h)
//   DIR/<sensor>/NNNNNN.png    depth of frame NNNNNN (16-bit PNG in millimetres, 0 = invalid;
//                              sensors/image_io.h)
//
// The index is appended frame by frame, so an interrupted recording stays readable up to its last
// complete frame.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "sensors/image.h"
#include "sensors/sensor.h"

namespace cellwatch {

class FrameSetWriter {
 public:
  // Creates DIR (and parents), writes the calibrations and starts the index. Throws ConfigError on
  // I/O failure, for duplicate sensor names, or when DIR already holds a frame set and `overwrite`
  // is false.
  FrameSetWriter(const std::string& dir, std::span<const Sensor> sensors, bool overwrite = false);

  // Writes one synchronised frame, depth[i] from sensor i. Throws ConfigError for a wrong image
  // count or size, a frame number not above the previous one, a non-finite or decreasing time,
  // or I/O failure.
  void write(int frame, double time, std::span<const DepthImage> depth);

  const std::string& directory() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::string> names_;
  std::vector<int> widths_, heights_;
  int last_frame_ = -1;
  double last_time_ = -1e300;
};

enum class FrameStatus { ok, missing, unreadable, wrong_size };
const char* to_string(FrameStatus status);

class FrameSet {
 public:
  // Reads the index and calibrations. Throws ConfigError naming the file, key and value.
  static FrameSet open(const std::string& dir);

  const std::string& directory() const { return dir_; }
  const std::vector<Sensor>& sensors() const { return sensors_; }
  int frame_count() const { return static_cast<int>(frames_.size()); }
  // The k-th recorded frame's number and time (seconds).
  int frame_number(int k) const { return frames_[static_cast<size_t>(k)]; }
  double time(int k) const { return times_[static_cast<size_t>(k)]; }
  std::string depth_path(int k, int sensor) const;

  // Reads the depth image of recorded frame k from sensor `sensor` into `depth` (reusing its
  // capacity). Never throws: a missing, unreadable or wrongly sized file gives that status (depth
  // then all invalid, at the sensor's size) and, if `message` is given, says why.
  FrameStatus read(int k, int sensor, DepthImage& depth, std::string* message = nullptr) const;

 private:
  std::string dir_;
  std::vector<Sensor> sensors_;
  std::vector<int> frames_;
  std::vector<double> times_;
};

// File name of a frame's depth image inside the sensor's folder ("000042.png").
std::string frame_file_name(int frame);

}  // namespace cellwatch
