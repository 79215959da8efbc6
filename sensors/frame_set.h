// Recorded frame sets: one folder per sequence, written by a simulation or a recorder and read
// back for replay.
//
//   DIR/frames.yaml            index: format, sensor names, depth file format, one {frame, time}
//                              line per frame
//   DIR/<sensor>.yaml          calibration of each sensor (sensors/calibration.h)
//   DIR/<sensor>/NNNNNN.png    depth of frame NNNNNN (16-bit PNG in millimetres, 0 = invalid;
//   DIR/<sensor>/NNNNNN.npy    or float32 metres, NaN = invalid, with `depth: npy`; image_io.h)
//
//   frames.yaml:
//     format: cellwatch-frames-1
//     sensors: [cam0, cam1]
//     depth: png                                   # optional: png (default) | npy
//     frames:
//       - {frame: 0, time: 0.0}                    # an image of every sensor at this time
//       - {frame: 1, time: 0.013, sensors: [cam1]} # optional subset: sensors need not share times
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

enum class DepthFileFormat { png, npy };
const char* to_string(DepthFileFormat format);
// "png" / "npy"; throws ConfigError naming `what` otherwise.
DepthFileFormat parse_depth_file_format(const std::string& text, const std::string& what);

class FrameSetWriter {
 public:
  // Creates DIR (and parents), writes the calibrations and starts the index. Throws ConfigError on
  // I/O failure, for duplicate sensor names, or when DIR already holds a frame set and `overwrite`
  // is false.
  FrameSetWriter(const std::string& dir, std::span<const Sensor> sensors, bool overwrite = false,
                 DepthFileFormat format = DepthFileFormat::png);

  // Writes one synchronised frame, depth[i] from sensor i. Throws ConfigError for a wrong image
  // count or size, a frame number not above the previous one, a non-finite or decreasing time,
  // or I/O failure.
  void write(int frame, double time, std::span<const DepthImage> depth);

  const std::string& directory() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::string> names_;
  std::vector<int> widths_, heights_;
  DepthFileFormat format_;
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
  DepthFileFormat depth_format() const { return format_; }
  // Whether recorded frame k has an image of `sensor` (its index line lists no subset, or lists it).
  bool holds(int k, int sensor) const { return holds_[static_cast<size_t>(k) * sensors_.size() + static_cast<size_t>(sensor)] != 0; }
  // Index of the sensor named `name`, -1 when there is none.
  int sensor_index(const std::string& name) const;
  std::string depth_path(int k, int sensor) const;

  // Reads the depth image of recorded frame k from sensor `sensor` into `depth` (reusing its
  // capacity). Never throws: a missing, unreadable or wrongly sized file gives that status (depth
  // then all invalid, at the sensor's size) and, if `message` is given, says why. A frame that
  // does not hold the sensor reads as missing.
  FrameStatus read(int k, int sensor, DepthImage& depth, std::string* message = nullptr) const;

 private:
  std::string dir_;
  std::vector<Sensor> sensors_;
  std::vector<int> frames_;
  std::vector<double> times_;
  std::vector<unsigned char> holds_;  // frame-major: frame k, sensor i at k * sensors + i
  DepthFileFormat format_ = DepthFileFormat::png;
};

// File name of a frame's depth image inside the sensor's folder ("000042.png", "000042.npy").
std::string frame_file_name(int frame, DepthFileFormat format = DepthFileFormat::png);

}  // namespace cellwatch
