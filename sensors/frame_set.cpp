#include "sensors/frame_set.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sensors/calibration.h"
#include "sensors/config_error.h"
#include "sensors/config_node.h"
#include "sensors/image_io.h"
#include "sensors/number_text.h"

namespace cellwatch {

namespace fs = std::filesystem;

namespace {

constexpr const char* kIndex = "frames.yaml";
constexpr const char* kFormat = "cellwatch-frames-1";

std::string join(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

}  // namespace

std::string frame_file_name(int frame, DepthFileFormat format) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06d.%s", frame, to_string(format));
  return buf;
}

const char* to_string(DepthFileFormat f) { return f == DepthFileFormat::npy ? "npy" : "png"; }

DepthFileFormat parse_depth_file_format(const std::string& text, const std::string& what) {
  if (text == "png") return DepthFileFormat::png;
  if (text == "npy") return DepthFileFormat::npy;
  throw ConfigError(what + ": expected png or npy, got " + text);
}

const char* to_string(FrameStatus s) {
  switch (s) {
    case FrameStatus::ok:
      return "ok";
    case FrameStatus::missing:
      return "missing";
    case FrameStatus::unreadable:
      return "unreadable";
    case FrameStatus::wrong_size:
      return "wrong_size";
  }
  return "?";
}

FrameSetWriter::FrameSetWriter(const std::string& dir, std::span<const Sensor> sensors, bool overwrite,
                               DepthFileFormat format)
    : dir_(dir), format_(format) {
  if (sensors.empty()) throw ConfigError(dir + ": a frame set needs at least one sensor");
  std::set<std::string> seen;
  for (const Sensor& s : sensors) {
    if (!seen.insert(s.name()).second) throw ConfigError(dir + ": duplicate sensor name '" + s.name() + "'");
    names_.push_back(s.name());
    widths_.push_back(s.width());
    heights_.push_back(s.height());
  }
  const std::string index = join(dir, kIndex);
  std::error_code ec;
  if (fs::exists(index, ec) && !overwrite)
    throw ConfigError(index + ": a frame set exists already (not overwriting a recording)");
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError(dir + ": cannot create directory: " + ec.message());
  for (const Sensor& s : sensors) {
    write_calibration(join(dir, s.name() + ".yaml"), s);
    fs::create_directories(join(dir, s.name()), ec);
    if (ec) throw ConfigError(join(dir, s.name()) + ": cannot create directory: " + ec.message());
  }
  std::ofstream out(index, std::ios::trunc);
  out << "format: " << kFormat << "\n";
  if (format == DepthFileFormat::png)
    out << "# depth: <sensor>/NNNNNN.png, 16-bit PNG in millimetres, 0 = invalid; calibration: <sensor>.yaml\n";
  else
    out << "# depth: <sensor>/NNNNNN.npy, float32 metres (height, width), NaN = invalid; calibration: <sensor>.yaml\n";
  out << "sensors: [";
  for (size_t i = 0; i < names_.size(); ++i) out << (i ? ", " : "") << names_[i];
  out << "]\ndepth: " << to_string(format) << "\nframes:\n";
  if (!out) throw ConfigError(index + ": write failed");
}

void FrameSetWriter::write(int frame, double time, std::span<const DepthImage> depth) {
  const std::string index = join(dir_, kIndex);
  if (depth.size() != names_.size())
    throw ConfigError(index + ": frame " + std::to_string(frame) + " has " + std::to_string(depth.size()) +
                      " images for " + std::to_string(names_.size()) + " sensors");
  if (frame <= last_frame_)
    throw ConfigError(index + ": frame number " + std::to_string(frame) + " not above the previous " +
                      std::to_string(last_frame_));
  if (!std::isfinite(time) || time < last_time_)
    throw ConfigError(index + ": frame " + std::to_string(frame) + " time " + exact_number_text(time) +
                      " is not finite or decreases");
  for (size_t i = 0; i < names_.size(); ++i) {
    if (depth[i].width != widths_[i] || depth[i].height != heights_[i])
      throw ConfigError(index + ": frame " + std::to_string(frame) + ": image of sensor '" + names_[i] + "' is " +
                        std::to_string(depth[i].width) + "x" + std::to_string(depth[i].height) + ", expected " +
                        std::to_string(widths_[i]) + "x" + std::to_string(heights_[i]));
    const std::string path = join(join(dir_, names_[i]), frame_file_name(frame, format_));
    if (format_ == DepthFileFormat::npy)
      write_depth_npy(path, depth[i]);
    else
      write_depth_png(path, depth[i]);
  }
  // The index line last: a frame is listed only once all its images exist.
  std::ofstream out(index, std::ios::app);
  out << "  - {frame: " << frame << ", time: " << exact_number_text(time) << "}\n";
  if (!out) throw ConfigError(index + ": write failed");
  last_frame_ = frame;
  last_time_ = time;
}

FrameSet FrameSet::open(const std::string& dir) {
  FrameSet fset;
  fset.dir_ = dir;
  const ConfigNode root = ConfigNode::load_file(join(dir, kIndex));
  root.check_keys({"format", "sensors", "depth", "frames"});
  const ConfigNode format = root["format"];
  if (format.as_string() != kFormat) format.fail(std::string("expected ") + kFormat + ", got " + format.text());
  const ConfigNode names = root["sensors"];
  if (!names.is_sequence() || names.size() == 0) names.fail("expected a list of sensor names, got " + names.text());
  std::set<std::string> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string name = names[i].as_string();
    if (!seen.insert(name).second) names[i].fail("duplicate sensor name '" + name + "'");
    fset.sensors_.push_back(load_calibration(join(dir, name + ".yaml")));
    if (fset.sensors_.back().name() != name)
      names[i].fail("calibration file " + name + ".yaml names camera '" + fset.sensors_.back().name() + "'");
  }
  if (root.has("depth")) {
    const ConfigNode d = root["depth"];
    try {
      fset.format_ = parse_depth_file_format(d.as_string(), "depth");
    } catch (const ConfigError&) {
      d.fail("expected png or npy, got " + d.text());
    }
  }
  const size_t n = fset.sensors_.size();
  const ConfigNode frames = root["frames"];
  if (frames.exists() && !frames.is_sequence()) frames.fail("expected a list of {frame, time}, got " + frames.text());
  for (size_t k = 0; k < frames.size(); ++k) {
    const ConfigNode f = frames[k];
    f.check_keys({"frame", "time", "sensors"});
    const ConfigNode subset = f["sensors"];
    if (!subset.exists()) {
      fset.holds_.insert(fset.holds_.end(), n, 1);
    } else {
      if (!subset.is_sequence() || subset.size() == 0)
        subset.fail("expected a non-empty list of sensor names, got " + subset.text());
      fset.holds_.insert(fset.holds_.end(), n, 0);
      for (size_t j = 0; j < subset.size(); ++j) {
        const int i = fset.sensor_index(subset[j].as_string());
        if (i < 0) subset[j].fail("no sensor named '" + subset[j].as_string() + "' in sensors");
        fset.holds_[k * n + static_cast<size_t>(i)] = 1;
      }
    }
    const int number = f["frame"].as_int();
    const double t = f["time"].as_double();
    if (!fset.frames_.empty() && number <= fset.frames_.back())
      f["frame"].fail("frame numbers must increase, got " + std::to_string(number) + " after " +
                      std::to_string(fset.frames_.back()));
    if (!fset.times_.empty() && t < fset.times_.back())
      f["time"].fail("times must not decrease, got " + f["time"].text());
    fset.frames_.push_back(number);
    fset.times_.push_back(t);
  }
  return fset;
}

int FrameSet::sensor_index(const std::string& name) const {
  for (size_t i = 0; i < sensors_.size(); ++i)
    if (sensors_[i].name() == name) return static_cast<int>(i);
  return -1;
}

std::string FrameSet::depth_path(int k, int sensor) const {
  return join(join(dir_, sensors_[static_cast<size_t>(sensor)].name()), frame_file_name(frame_number(k), format_));
}

FrameStatus FrameSet::read(int k, int sensor, DepthImage& depth, std::string* message) const {
  const Sensor& s = sensors_[static_cast<size_t>(sensor)];
  const std::string path = depth_path(k, sensor);
  auto invalid = [&](FrameStatus status, const std::string& why) {
    depth.resize(s.width(), s.height(), kInvalidDepth);
    if (message) *message = path + ": " + why;
    return status;
  };
  if (!holds(k, sensor)) return invalid(FrameStatus::missing, "not in this frame (frames.yaml lists a subset)");
  std::error_code ec;
  if (!fs::exists(path, ec)) return invalid(FrameStatus::missing, "missing");
  try {
    if (format_ == DepthFileFormat::npy)
      read_depth_npy(path, depth);
    else
      read_depth_png(path, depth);
  } catch (const ConfigError& e) {
    std::string what = e.what();
    if (what.rfind(path + ": ", 0) == 0) what.erase(0, path.size() + 2);  // the path is prefixed below
    return invalid(FrameStatus::unreadable, what);
  }
  if (depth.width != s.width() || depth.height != s.height())
    return invalid(FrameStatus::wrong_size, "image is " + std::to_string(depth.width) + "x" +
                                                std::to_string(depth.height) + ", sensor '" + s.name() + "' is " +
                                                std::to_string(s.width()) + "x" + std::to_string(s.height()));
  if (message) message->clear();
  return FrameStatus::ok;
}

}  // namespace cellwatch
