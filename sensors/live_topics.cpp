#include "sensors/live_topics.h"

#include <cctype>

namespace cellwatch {

namespace {

// ROS 2 topic names, fully qualified: "/a/b_c" (no empty, trailing or leading-digit tokens).
std::string read_topic(const ConfigNode& n) {
  const std::string t = n.as_string();
  bool ok = t.size() > 1 && t.front() == '/' && t.back() != '/';
  for (size_t i = 1; ok && i < t.size(); ++i) {
    const auto c = static_cast<unsigned char>(t[i]);
    if (c == '/')
      ok = t[i - 1] != '/';
    else if (t[i - 1] == '/')
      ok = std::isalpha(c) || c == '_';
    else
      ok = std::isalnum(c) || c == '_';
  }
  if (!ok) n.fail("expected an absolute ROS topic name such as /cam0/depth/image_rect_raw, got '" + t + "'");
  return t;
}

}  // namespace

LiveTopics LiveTopics::defaults(const std::vector<Sensor>& sensors) {
  LiveTopics t;
  for (const Sensor& s : sensors)
    t.sensors.push_back({"/" + s.name() + "/depth/image_rect_raw", "/" + s.name() + "/depth/camera_info"});
  return t;
}

LiveTopics read_live_topics(const ConfigNode& live, const std::vector<Sensor>& sensors) {
  LiveTopics t = LiveTopics::defaults(sensors);
  if (!live.exists()) return t;
  live.check_keys({"rate_hz", "joint_states", "reports", "sensors"});
  if (live.has("rate_hz")) t.rate_hz = live["rate_hz"].as_positive();
  if (live.has("joint_states")) t.joint_states = read_topic(live["joint_states"]);
  if (live.has("reports")) t.reports = read_topic(live["reports"]);
  const ConfigNode per_sensor = live["sensors"];
  if (!per_sensor.exists()) return t;
  if (!per_sensor.is_map()) per_sensor.fail("expected a map from sensor names to topics, got " + per_sensor.text());
  for (const std::string& name : per_sensor.keys()) {
    const ConfigNode n = per_sensor[name];
    size_t i = 0;
    while (i < sensors.size() && sensors[i].name() != name) ++i;
    if (i == sensors.size()) {
      std::string known;
      for (const Sensor& s : sensors) known += (known.empty() ? "" : ", ") + s.name();
      n.fail("the cell has no sensor '" + name + "' (its sensors: " + known + ")");
    }
    n.check_keys({"image", "camera_info"});
    if (n.has("image")) t.sensors[i].image = read_topic(n["image"]);
    if (n.has("camera_info")) t.sensors[i].camera_info = read_topic(n["camera_info"]);
  }
  // Two cameras on one topic would each take the other's frames.
  for (size_t i = 0; i < sensors.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (t.sensors[i].image == t.sensors[j].image)
        per_sensor[sensors[i].name()].fail("image topic " + t.sensors[i].image + " is also sensor " +
                                           sensors[j].name() + "'s");
  return t;
}

}  // namespace cellwatch
