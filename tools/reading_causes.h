// Why a simulated pixel has no reading: the scene rendered once more with unlimited range tells a
// surface beyond the sensor's range, one nearer than its minimum range, no surface at all (open
// sky) and, where the frame is invalid although a surface lies in range, a dropout. The engine
// sees only "no reading"; in simulation `run` and `check` name the cause.
#pragma once

#include <span>
#include <vector>

#include "engine/engine.h"
#include "engine/object_attribution.h"
#include "sensors/image.h"
#include "sensors/raycast_scene.h"
#include "sensors/sensor.h"

namespace cellwatch::tools {

class ReadingCauses {
 public:
  enum Cause { reading, beyond_range, nearer_than_min, no_return, dropout, cause_count };

  explicit ReadingCauses(std::span<const Sensor> sensors);

  // Renders `scene` (at its current time) into every sensor without range limits.
  void render(const RaycastScene& scene);
  // The cause of sensor i's pixel p given the frame's value there.
  Cause cause(int sensor, size_t pixel, float frame_depth) const;
  // The true range-unlimited depth of sensor i's pixel p (NaN: no surface).
  float depth(int sensor, size_t pixel) const { return depth_[static_cast<size_t>(sensor)].pixels[pixel]; }
  int id(int sensor, size_t pixel) const { return ids_[static_cast<size_t>(sensor)].pixels[pixel]; }  // -1: none
  // Moves a no-reading segment's pixels to the cause the scene tells (beyond / nearer; no return
  // and dropouts stay "no reading") and re-decides its kind. `labels`: the engine's labels of the
  // sensor, `frame`: the frame it ran on.
  void refine(SegmentExplanation& segment, std::span<const std::int32_t> labels, std::span<const float> frame) const;
  // Every segment of an explanation, with the engine's labels of its last cycle and its frames.
  void refine(std::vector<SegmentExplanation>& segments, const Engine& engine, std::span<const DepthImage> frames) const;

 private:
  std::vector<Sensor> unlimited_;
  std::vector<Sensor> limited_;
  std::vector<DepthImage> depth_;
  std::vector<IdImage> ids_;
};

}  // namespace cellwatch::tools
