#include "tools/stop_cause.h"


#include "tools/text_format.h"

namespace cellwatch::tools {

namespace {

std::string key_of(int sensor) { return "sensors[" + std::to_string(sensor) + "]"; }

// What a segment shows, in words with its numbers.
std::string segment_words(const SegmentExplanation& e, const Sensor& s) {
  const std::string px = count_text(e.pixels) + " pixels";
  // Hidden segments: the pixels without a reading, and the measured neighbours the footprint
  // dilation took in (their rays are occupied too).
  const std::string occupied = px + " with whole rays occupied, ";
  switch (e.kind) {
    case SegmentKind::beyond_range:
      return occupied + count_text(e.beyond_range) + " without a reading, beyond the " + metres_text(s.max_range()) + " range";
    case SegmentKind::nearer_than_min:
      return occupied + count_text(e.nearer_than_min) + " without a reading, nearer than the minimum range of " +
             metres_text(s.min_range());
    case SegmentKind::no_reading: return occupied + count_text(e.no_reading) + " without a reading (dropout or no return)";
    case SegmentKind::in_front_of_box: return occupied + count_text(e.in_front) + " seeing a surface in front of the clip box";
    case SegmentKind::boundary_band:
      return px + " of surface within the noise band of the clip box's boundary (" + count_text(e.boundary) +
             " of them)";
    case SegmentKind::near_known:
      return "a surface of " + px + " next to a known body's pixels, " + count_text(e.unmatched) +
             " of them on its image and within a depth jump of it (the body's own, measured too near)";
    case SegmentKind::object_at_known:
      return "a surface of " + px + " of an object at a known body (" + count_text(e.on_known) +
             " on the body's image, " + count_text(e.unmatched) + " of them within a depth jump of it)";
    case SegmentKind::known: return px + " of a known body";
    case SegmentKind::surface: return "a surface of " + px;
    case SegmentKind::not_intersected: return "not intersected (a cover)";
  }
  return px;
}

int hidden_rank(SegmentKind k) {  // which hidden kind names the cause when several sensors have one
  switch (k) {
    case SegmentKind::beyond_range: return 4;
    case SegmentKind::nearer_than_min: return 3;
    case SegmentKind::in_front_of_box: return 2;
    case SegmentKind::no_reading: return 1;
    default: return 0;
  }
}

}  // namespace

const char* to_string(StopCause c) {
  switch (c) {
    case StopCause::true_object: return "true object";
    case StopCause::beyond_range: return "pixels beyond range";
    case StopCause::nearer_than_min: return "pixels nearer than minimum range";
    case StopCause::no_reading: return "pixels without a reading (dropout, no return)";
    case StopCause::in_front_of_box: return "occluder in front of the clip box";
    case StopCause::boundary_specks: return "specks at the clip box boundary";
    case StopCause::robot_adjacent: return "robot-adjacent leftover";
    case StopCause::robot_blind_spot: return "blind spot at the robot (behind it and an object beside it)";
    case StopCause::pseudo_object: return "pseudo-object (space no sensor sees)";
    case StopCause::unknown_object: return "unknown object (real or pseudo-object)";
    case StopCause::frame: return "frame missing, stale or mis-sized";
    case StopCause::joint_state: return "bad joint state";
    case StopCause::failure: return "hull or distance failure";
    case StopCause::camera: return "camera integrity (moved, covered or blinded)";
    case StopCause::cause_count: break;
  }
  return "unknown";
}

const char* to_key(StopCause c) {
  switch (c) {
    case StopCause::true_object: return "true_object";
    case StopCause::beyond_range: return "beyond_range";
    case StopCause::nearer_than_min: return "nearer_than_min";
    case StopCause::no_reading: return "no_reading";
    case StopCause::in_front_of_box: return "in_front_of_box";
    case StopCause::boundary_specks: return "boundary_specks";
    case StopCause::robot_adjacent: return "robot_adjacent";
    case StopCause::robot_blind_spot: return "robot_blind_spot";
    case StopCause::pseudo_object: return "pseudo_object";
    case StopCause::unknown_object: return "unknown_object";
    case StopCause::frame: return "frame";
    case StopCause::joint_state: return "joint_state";
    case StopCause::failure: return "failure";
    case StopCause::camera: return "camera";
    case StopCause::cause_count: break;
  }
  return "unknown";
}

const char* advice(StopCause c) {
  switch (c) {
    case StopCause::true_object: return "an object is in the robot's path: nothing to change in the cell's setup";
    case StopCause::beyond_range:
      return "raise the sensor's range (sensors[i].range), aim it so that every pixel sees a surface within range, "
             "or put a backdrop or ceiling within range and list it in engine.known_objects";
    case StopCause::nearer_than_min:
      return "move the sensor away from the near surface, or lower sensors[i].range[0] if the camera measures that close";
    case StopCause::no_reading:
      return "dropouts and open sky occupy whole rays: add a backdrop or ceiling (engine.known_objects), or another "
             "sensor that sees that space";
    case StopCause::in_front_of_box:
      return "something outside the clip box blocks the view into it: move it, make it a known object "
             "(engine.known_objects), or grow cell.clip_box to contain it";
    case StopCause::boundary_specks:
      return "move cell.clip_box's face away from the floor or wall by more than the sensor's noise margin";
    case StopCause::robot_adjacent:
      return "pixels next to the robot were not recognised as it: check the calibration (engine.calibration_error, "
             "engine.match_sigmas) and the robot model";
    case StopCause::robot_blind_spot:
      return "an object in front of or beside the robot (or a known object) hides space next to it, which the body "
             "itself hides from the other sensors: add a sensor that sees past the object to that side of the body, or "
             "move the object (a fixed one can be made known: engine.known_objects)";
    case StopCause::pseudo_object:
      return "space every sensor's view is blocked from: add a sensor that sees behind the objects, or move them";
    case StopCause::unknown_object:
      return "run with ground truth (a simulation) or `cellwatch picture` to tell a real object from a pseudo-object";
    case StopCause::frame: return "check the sensors' frame delivery and engine.max_frame_age";
    case StopCause::joint_state: return "check the joint state given to the engine";
    case StopCause::failure: return "report it: a geometric computation failed (the cycle stopped safely)";
    case StopCause::camera:
      return "a covered or blinded camera: clear its view; a moved camera: recalibrate it (sensors[i].pose) and "
             "restart, which learns the static cell anew";
    case StopCause::cause_count: break;
  }
  return "";
}

std::string image_region(const SegmentExplanation& e, const Sensor& s) {
  if (e.u_max < e.u_min) return "nowhere";
  const double cu = 0.5 * (e.u_min + e.u_max) / std::max(1, s.width() - 1);
  const double cv = 0.5 * (e.v_min + e.v_max) / std::max(1, s.height() - 1);
  const char* row = cv < 1.0 / 3 ? "top" : cv > 2.0 / 3 ? "bottom" : "";
  const char* col = cu < 1.0 / 3 ? "left" : cu > 2.0 / 3 ? "right" : "";
  std::string where;
  if (*row && *col) where = std::string("the ") + row + "-" + col + (e.at_border ? " corner" : " part");
  else if (*row || *col) where = std::string("the ") + (*row ? row : col) + (e.at_border ? " edge" : " part");
  else where = "the centre";
  return where + " (pixels " + std::to_string(e.u_min) + "-" + std::to_string(e.u_max) + " x " +
         std::to_string(e.v_min) + "-" + std::to_string(e.v_max) + ")";
}

std::string members_text(std::span<const SegmentExplanation> ex, std::span<const Sensor> sensors) {
  std::string text;
  bool first = true;
  for (const SegmentExplanation& e : ex) {
    if (e.sensor < 0 || e.sensor >= static_cast<int>(sensors.size())) continue;
    const Sensor& s = sensors[static_cast<size_t>(e.sensor)];
    text += (first ? ": it is " : ", intersected with ") + s.name() + "'s ";
    text += e.segment < 0 ? std::string("image (not intersected: a cover)")
                          : "segment " + std::to_string(e.segment) + " — " + segment_words(e, s) + ", in " +
                                image_region(e, s);
    first = false;
  }
  return text;
}

std::string truth_text(std::optional<ObjectClass> truth) {
  if (!truth) return "";
  switch (*truth) {
    case ObjectClass::true_object: return "; ground truth: a real object";
    case ObjectClass::pseudo: return "; ground truth: no object (a pseudo-object)";
    case ObjectClass::unknown: return "";
    default: return "; ground truth: the robot only";
  }
}

StopExplanation explain_stop(const CycleReport& r, std::span<const Sensor> sensors, std::optional<ObjectClass> truth,
                             std::span<const std::string> link_names) {
  StopExplanation out;
  out.text = r.reason_text;
  // A stop that is not a collision: its cause, the sensor the reason names, the generic advice.
  const auto stop = [&](StopCause cause) {
    out.cause = cause;
    out.sensor = cause == StopCause::joint_state ? -1 : r.reason_sensor;
    out.fix = advice(cause);
    return out;
  };
  switch (r.reason) {
    case UnsafeReason::frame_missing:
    case UnsafeReason::frame_stale:
    case UnsafeReason::frame_size: return stop(StopCause::frame);
    case UnsafeReason::camera_moved:
    case UnsafeReason::camera_blinded: return stop(StopCause::camera);
    case UnsafeReason::robot_mismatch:
    case UnsafeReason::joint_state: return stop(StopCause::joint_state);
    case UnsafeReason::hull_failed:
    case UnsafeReason::distance_failed: return stop(StopCause::failure);
    default: break;
  }
  // A collision: what the colliding object is made of.
  const auto& ex = r.collision_explain;
  std::string text = "fused object " + std::to_string(r.collision_object) + " meets zone " +
                     std::to_string(r.collision_zone) + " (" +
                     (r.collision_link >= 0 && r.collision_link < static_cast<int>(link_names.size())
                          ? link_names[static_cast<size_t>(r.collision_link)]
                          : "link " + std::to_string(r.collision_link)) +
                     ", configuration " + std::to_string(r.collision_config) + ")";
  text += members_text(ex, sensors);
  int hidden = -1, band = -1, near_known = -1, at_known = -1;
  for (size_t k = 0; k < ex.size(); ++k) {
    const SegmentExplanation& e = ex[k];
    if (e.sensor < 0 || e.sensor >= static_cast<int>(sensors.size())) continue;
    const int rank = hidden_rank(e.kind);
    if (rank > 0 && (hidden < 0 || rank > hidden_rank(ex[static_cast<size_t>(hidden)].kind) ||
                     (rank == hidden_rank(ex[static_cast<size_t>(hidden)].kind) && e.pixels > ex[static_cast<size_t>(hidden)].pixels)))
      hidden = static_cast<int>(k);
    if (e.kind == SegmentKind::boundary_band && band < 0) band = static_cast<int>(k);
    if (e.kind == SegmentKind::near_known && near_known < 0) near_known = static_cast<int>(k);
    if (e.kind == SegmentKind::object_at_known && at_known < 0) at_known = static_cast<int>(k);
  }
  text += truth_text(truth);
  out.text = text;

  // A member whose shadow is a thin layer at the box's far side (a floor or wall inside the noise
  // band) names the cause even when ground truth finds the floor in the object: the layer touches it.
  const bool is_true = truth == ObjectClass::true_object;
  if (band >= 0) {
    out.cause = StopCause::boundary_specks;
    out.sensor = ex[static_cast<size_t>(band)].sensor;
  } else if (is_true) {
    out.cause = StopCause::true_object;
  } else if (hidden >= 0) {
    const SegmentExplanation& e = ex[static_cast<size_t>(hidden)];
    out.sensor = e.sensor;
    out.cause = e.kind == SegmentKind::beyond_range      ? StopCause::beyond_range
                : e.kind == SegmentKind::nearer_than_min ? StopCause::nearer_than_min
                : e.kind == SegmentKind::in_front_of_box ? StopCause::in_front_of_box
                                                         : StopCause::no_reading;
  } else if (near_known >= 0) {  // (not a true object: that came first)
    out.cause = StopCause::robot_adjacent;
    out.sensor = ex[static_cast<size_t>(near_known)].sensor;
  } else if (at_known >= 0) {  // the other members are known bodies' (or more such objects)
    out.cause = StopCause::robot_blind_spot;
    out.sensor = ex[static_cast<size_t>(at_known)].sensor;
  } else if (truth == ObjectClass::robot_adjacent || truth == ObjectClass::robot_piece) {
    out.cause = StopCause::robot_adjacent;
  } else if (truth == ObjectClass::pseudo) {
    out.cause = StopCause::pseudo_object;
  } else {
    out.cause = StopCause::unknown_object;
  }

  // The fix, with the sensor's key and numbers where there is one.
  if (out.sensor >= 0 && out.sensor < static_cast<int>(sensors.size())) {
    const Sensor& s = sensors[static_cast<size_t>(out.sensor)];
    const std::string key = key_of(out.sensor);
    // A few such pixels at the image border: isolated dropouts or outliers (noise). Inside the
    // image they would be specks and removed; at the border they are kept (what lies beyond is
    // unseen), each occupying its whole ray.
    if (hidden >= 0) {
      const SegmentExplanation& e = ex[static_cast<size_t>(hidden)];
      const int own = e.no_reading + e.beyond_range + e.nearer_than_min + e.in_front;
      if (e.at_border && own <= 4) {
        out.fix = s.name() + ": " + count_text(own) +
                  " noisy pixel(s) at the image border (a dropout or an outlier) occupy their whole rays, a sliver along "
                  "the edge of S; a sensor with fewer dropouts and outliers, or another sensor that sees that edge of S, "
                  "removes them";
        return out;
      }
    }
    switch (out.cause) {
      case StopCause::beyond_range:
        out.fix = s.name() + " sees beyond its " + metres_text(s.max_range()) + " range: raise " + key +
                  ".range[1], aim it so that every pixel sees a surface within range, or put a backdrop or "
                  "ceiling within range and list it in engine.known_objects";
        break;
      case StopCause::nearer_than_min:
        out.fix = s.name() + " sees a surface nearer than its " + metres_text(s.min_range()) +
                  " minimum range: move it away from that surface, or lower " + key +
                  ".range[0] if the camera measures that close";
        break;
      case StopCause::boundary_specks:
        out.fix = s.name() + " measures a floor or wall within its noise band of the clip box's boundary: " +
                  advice(out.cause) + " (`cellwatch check` gives the numbers)";
        break;
      case StopCause::robot_blind_spot:
        out.fix = s.name() + " (its segment " + std::to_string(ex[static_cast<size_t>(at_known)].segment) +
                  "): " + advice(out.cause);
        break;
      default:
        out.fix = s.name() + ": " + advice(out.cause);
        break;
    }
  } else {
    out.fix = advice(out.cause);
  }
  return out;
}

}  // namespace cellwatch::tools
