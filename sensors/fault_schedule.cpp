#include "sensors/fault_schedule.h"

#include <cmath>
#include <limits>

#include "sensors/config_error.h"
#include "sensors/pose_config.h"

namespace cellwatch {

namespace {

double read_value(const ConfigNode& n) {
  if (n.is_scalar()) {
    const std::string s = n.as_string();
    if (s == "nan" || s == ".nan" || s == ".NaN" || s == "NaN") return std::numeric_limits<double>::quiet_NaN();
  }
  return n.as_double();
}

FaultSchedule::Fault read_fault(const ConfigNode& f, std::span<const Sensor> sensors) {
  f.check_keys({"sensor", "joints", "at", "from", "to", "move", "drop", "delay", "cover", "value", "offset"});
  FaultSchedule::Fault fault;
  using Kind = FaultSchedule::Kind;
  const bool joints = f.has("joints");
  if (joints == f.has("sensor")) f.fail("expected exactly one of sensor: <name> or joints: true, got " + f.text());
  if (joints && !f["joints"].as_bool()) f["joints"].fail("expected true, got " + f["joints"].text());
  const std::vector<const char*> effects = joints ? std::vector<const char*>{"value", "offset"}
                                                  : std::vector<const char*>{"move", "drop", "delay", "cover"};
  int given = 0;
  for (const char* key : {"move", "drop", "delay", "cover", "value", "offset"}) {
    if (!f.has(key)) continue;
    bool allowed = false;
    for (const char* e : effects) allowed = allowed || std::string(e) == key;
    if (!allowed) f[key].fail(std::string("not a ") + (joints ? "joint" : "sensor") + " fault, got " + f[key].text());
    ++given;
  }
  if (given != 1) f.fail("expected exactly one effect (" + std::string(joints ? "value, offset" : "move, drop, delay, cover") +
                         "), got " + f.text());
  if (!joints) {
    const std::string name = f["sensor"].as_string();
    for (size_t i = 0; i < sensors.size(); ++i)
      if (sensors[i].name() == name) fault.sensor = static_cast<int>(i);
    if (fault.sensor < 0) f["sensor"].fail("no sensor named '" + name + "'");
  }
  if (f.has("at") && (f.has("from") || f.has("to"))) f["at"].fail("give either at or from/to, got " + f.text());
  if (f.has("at")) {
    fault.from = f["at"].as_double();
    fault.to = std::numeric_limits<double>::infinity();
  } else {
    fault.from = f["from"].as_double();
    fault.to = f.has("to") ? f["to"].as_double() : std::numeric_limits<double>::infinity();
    if (!(fault.to > fault.from)) f["to"].fail("expected a time after from = " + f["from"].text() + ", got " + f["to"].text());
  }
  if (!std::isfinite(fault.from)) f[f.has("at") ? "at" : "from"].fail("expected a finite time");
  if (f.has("move")) {
    fault.kind = Kind::move;
    const ConfigNode m = f["move"];
    m.check_keys({"position", "rpy"});
    fault.X_SM = read_pose(m);
  } else if (f.has("drop") || f.has("cover")) {
    const char* key = f.has("drop") ? "drop" : "cover";
    fault.kind = f.has("drop") ? Kind::drop : Kind::cover;
    if (!f[key].as_bool()) f[key].fail("expected true, got " + f[key].text());
  } else if (f.has("delay")) {
    fault.kind = Kind::delay;
    fault.delay = f["delay"].as_positive();
  } else if (f.has("value")) {
    fault.kind = Kind::joint_value;
    fault.value = read_value(f["value"]);
  } else {
    fault.kind = Kind::joint_offset;
    fault.offset = f["offset"].as_doubles();
    for (size_t j = 0; j < fault.offset.size(); ++j)
      if (!std::isfinite(fault.offset[j])) f["offset"][j].fail("expected a finite number");
  }
  return fault;
}

}  // namespace

FaultSchedule::FaultSchedule(const ConfigNode& faults, std::span<const Sensor> sensors) {
  if (!faults.exists()) return;
  if (!faults.is_sequence()) faults.fail("expected a list of faults, got " + faults.text());
  for (size_t k = 0; k < faults.size(); ++k) faults_.push_back(read_fault(faults[k], sensors));
}

bool FaultSchedule::any(Kind kind, int sensor, double t) const {
  for (const Fault& f : faults_)
    if (f.kind == kind && f.sensor == sensor && f.active(t)) return true;
  return false;
}

bool FaultSchedule::moved(int sensor, double t) const { return any(Kind::move, sensor, t); }

Pose FaultSchedule::sensor_pose(int sensor, double t, const Pose& X_WS) const {
  Pose X = X_WS;
  for (const Fault& f : faults_)
    if (f.kind == Kind::move && f.sensor == sensor && f.active(t)) X = X * f.X_SM;
  return X;
}

double FaultSchedule::timestamp(int sensor, double t) const {
  double stamp = t;
  for (const Fault& f : faults_)
    if (f.kind == Kind::delay && f.sensor == sensor && f.active(t)) stamp -= f.delay;
  return stamp;
}

void FaultSchedule::corrupt_joints(double t, std::span<double> q) const {
  for (const Fault& f : faults_) {
    if (f.sensor >= 0 || !f.active(t)) continue;
    if (f.kind == Kind::joint_value) {
      for (double& v : q) v = f.value;
    } else {
      for (size_t j = 0; j < q.size() && j < f.offset.size(); ++j) q[j] += f.offset[j];
    }
  }
}

}  // namespace cellwatch
