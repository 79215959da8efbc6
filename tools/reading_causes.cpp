#include "tools/reading_causes.h"

#include <cmath>

namespace cellwatch::tools {

ReadingCauses::ReadingCauses(std::span<const Sensor> sensors) {
  for (const Sensor& s : sensors) {
    limited_.push_back(s);
    Sensor::Config c = s.config();
    c.min_range = 1e-4;
    c.max_range = 1e4;
    unlimited_.emplace_back(c);
  }
  depth_.resize(sensors.size());
  ids_.resize(sensors.size());
}

void ReadingCauses::render(const RaycastScene& scene) {
  for (size_t i = 0; i < unlimited_.size(); ++i)
    scene.render(unlimited_[i], depth_[i], ids_[i], RenderOptions{.restrict_to_parts = false});
}

ReadingCauses::Cause ReadingCauses::cause(int sensor, size_t p, float frame_depth) const {
  const Sensor& s = limited_[static_cast<size_t>(sensor)];
  if (frame_depth > 0 && std::isfinite(frame_depth) && s.in_range(frame_depth)) return reading;
  const float d = depth(sensor, p);
  if (!(d > 0 && std::isfinite(d))) return no_return;
  if (d > s.max_range()) return beyond_range;
  if (d < s.min_range()) return nearer_than_min;
  return dropout;
}

void ReadingCauses::refine(SegmentExplanation& e, std::span<const std::int32_t> labels, std::span<const float> frame) const {
  if (e.segment < 0 || e.sensor < 0 || e.no_reading == 0 || static_cast<size_t>(e.sensor) >= depth_.size()) return;
  if (labels.size() != frame.size() || labels.size() != depth_[static_cast<size_t>(e.sensor)].pixels.size()) return;
  const std::int32_t label = e.segment + 1;
  const int w = limited_[static_cast<size_t>(e.sensor)].width();
  for (int y = e.v_min; y <= e.v_max; ++y)
    for (int x = e.u_min; x <= e.u_max; ++x) {
      const size_t p = static_cast<size_t>(y) * w + x;
      if (labels[p] != label) continue;
      const float f = frame[p];
      if (f > 0 && std::isfinite(f)) continue;  // the frame told its cause already
      const Cause c = cause(e.sensor, p, f);
      if (c == beyond_range) --e.no_reading, ++e.beyond_range;
      if (c == nearer_than_min) --e.no_reading, ++e.nearer_than_min;
    }
  if (is_hidden(e.kind)) e.kind = hidden_kind(e);
}

void ReadingCauses::refine(std::vector<SegmentExplanation>& segments, const Engine& engine,
                           std::span<const DepthImage> frames) const {
  for (SegmentExplanation& e : segments)
    if (e.segment >= 0 && e.sensor >= 0 && static_cast<size_t>(e.sensor) < frames.size())
      refine(e, engine.labels(e.sensor), frames[static_cast<size_t>(e.sensor)].pixels);
}

}  // namespace cellwatch::tools
