// Why a cycle stopped, in words a user can act on: one cause per unsafe cycle, taken from the
// report's explanation of the colliding object (CycleReport::collision_explain) and, in
// simulation, its ground truth; a sentence naming the sensors' segments, where they lie in the
// image and what they show; and what to change. Shared by `cellwatch run`'s summary and report.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "engine/cycle_report.h"
#include "sensors/sensor.h"
#include "tools/object_class.h"

namespace cellwatch::tools {

enum class StopCause {
  true_object,       // ground truth: a real object is in the zone
  beyond_range,      // some sensor's pixels read beyond its range: their whole rays are occupied
  nearer_than_min,   // a surface nearer than a sensor's minimum range
  no_reading,        // dropouts or no return (open sky, absorbing or shiny surfaces)
  in_front_of_box,   // an occluder in front of the clip box
  boundary_specks,   // measured surfaces within the noise band of the clip box's boundary
  robot_adjacent,    // measured pixels next to a known body's that were not recognised as it
  robot_blind_spot,  // space next to the robot (or a known object) hidden by the body from some
                     // sensors and by an object in front of or beside it from the others
  pseudo_object,     // ground truth: nothing there; space no sensor sees (paper Fig. 2)
  unknown_object,    // no ground truth: a measured object (real or a pseudo-object)
  frame,             // a frame missing, stale or of the wrong size
  joint_state,       // a bad joint state
  failure,           // a hull or distance computation failed
  camera,            // camera integrity: a sensor moved, covered or blinded
  cause_count
};
const char* to_string(StopCause cause);  // short label for the summary
const char* to_key(StopCause cause);     // the report's `stop_cause` ("beyond_range", "true_object", ...)
// What to change for this cause (generic; `explain_stop` gives the numbers for one stop).
const char* advice(StopCause cause);

struct StopExplanation {
  StopCause cause = StopCause::unknown_object;
  int sensor = -1;     // the sensor whose segment decided the cause (-1: none)
  std::string text;    // "fused object 3 meets zone 5 (link 2): it is cam0's segment 4, ..."
  std::string fix;     // what to change, with the sensor's key and numbers
};

// `truth`: the colliding object's class in simulation (tools/object_class.h), or none.
// Call only for unsafe cycles.
// `link_names`: the robot's links by index (may be empty: the text gives indices).
StopExplanation explain_stop(const CycleReport& report, std::span<const Sensor> sensors, std::optional<ObjectClass> truth,
                             std::span<const std::string> link_names = {});

// A fused object's members in words: ": it is cam0's segment 4 — 1,975 pixels ..., intersected with
// cam1's segment 2 — ..." (empty without members).
std::string members_text(std::span<const SegmentExplanation> segments, std::span<const Sensor> sensors);
// "; ground truth: a real object" (or a pseudo-object, the robot only); empty for none.
std::string truth_text(std::optional<ObjectClass> truth);

// Where a pixel box lies in the image, in words ("the top-left corner", "the bottom edge", "the centre").
std::string image_region(const SegmentExplanation& segment, const Sensor& sensor);

}  // namespace cellwatch::tools
