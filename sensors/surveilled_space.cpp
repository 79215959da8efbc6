#include "sensors/surveilled_space.h"

#include <sstream>
#include <string>

#include "kernels/intersect.h"
#include "sensors/config_error.h"

namespace cellwatch {

namespace {

std::string box_text(const Aabb& b) {
  std::ostringstream s;
  s << "[" << b.min.x << ", " << b.min.y << ", " << b.min.z << "] .. [" << b.max.x << ", " << b.max.y << ", " << b.max.z
    << "]";
  return s.str();
}

constexpr double kMinVolume = 1e-9;  // m^3

}  // namespace

SurveilledSpace::SurveilledSpace(std::span<const Sensor> sensors, const Aabb& clip_box) : clip_box_(clip_box) {
  if (clip_box.empty() || clip_box.volume() < kMinVolume)
    throw ConfigError("surveilled space: the clip box " + box_text(clip_box) + " is empty");
  if (sensors.empty()) throw ConfigError("surveilled space: no sensors");
  polytope_ = ConvexPolytope::box(clip_box);
  PolytopeClipper clipper;
  std::string names;
  for (const Sensor& s : sensors) {
    names += (names.empty() ? "'" : ", '") + s.name() + "'";
    bool alive = true;
    for (const Plane& plane : s.sampled_frustum().planes()) alive = alive && clipper.clip(polytope_, plane);
    if (!alive || polytope_.volume() < kMinVolume) {
      polytope_.clear();
      throw ConfigError("surveilled space is empty: the clip box " + box_text(clip_box) +
                        " and the visible volumes of sensors " + names + " have no common volume" +
                        (names.find(',') == std::string::npos ? "" : " (sensor '" + s.name() + "' removes the rest)"));
    }
  }
}

}  // namespace cellwatch
