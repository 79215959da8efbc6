#include "engine/report_json.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "engine/engine.h"

namespace cellwatch {

namespace {

using nlohmann::json;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json mesh(const ConvexPolytope& p, MeshSink* geometry) {
  if (geometry) {
    const std::vector<std::array<int, 3>> t = p.triangles();
    return {{"vertices", geometry->vertices(p.vertices())}, {"faces", geometry->faces(t)}};
  }
  json vertices = json::array(), faces = json::array();
  for (const Vec3& v : p.vertices()) vertices.push_back({v.x, v.y, v.z});
  for (const auto& t : p.triangles()) faces.push_back({t[0], t[1], t[2]});
  return {{"vertices", std::move(vertices)}, {"faces", std::move(faces)}};
}

json point(const Vec3& p) { return {p.x, p.y, p.z}; }

json cell_geometry(const Engine& engine, MeshSink* geometry) {
  const Aabb& box = engine.config().clip_box;
  json sensors = json::array();
  for (const Sensor& s : engine.sensors()) {
    const Mat3& R = s.X_WS().R;
    sensors.push_back({{"name", s.name()},
                       {"position", point(s.origin_W())},
                       {"rotation", {{R.m[0][0], R.m[0][1], R.m[0][2]}, {R.m[1][0], R.m[1][1], R.m[1][2]},
                                     {R.m[2][0], R.m[2][1], R.m[2][2]}}},
                       {"width", s.width()},
                       {"height", s.height()},
                       {"max_range", s.max_range()},
                       {"frustum", mesh(s.frustum(), geometry)}});
  }
  return {{"clip_box", {{"min", point(box.min)}, {"max", point(box.max)}}},
          {"surveilled_space", mesh(engine.surveilled_space(), geometry)},
          {"sensors", std::move(sensors)}};
}

json explain(const std::vector<SegmentExplanation>& segments, const char* truth) {
  json out = json::array();
  for (const SegmentExplanation& e : segments) {
    json s = {{"sensor", e.sensor}, {"segment", e.segment}, {"kind", to_string(e.kind)}, {"pixels", e.pixels}};
    if (e.pixels > 0) {
      s["box"] = {e.u_min, e.v_min, e.u_max, e.v_max};
      s["at_border"] = e.at_border;
      s["causes"] = {{"surface", e.surface},       {"boundary_band", e.boundary}, {"beyond_box", e.beyond_box},
                     {"no_reading", e.no_reading}, {"beyond_range", e.beyond_range},
                     {"nearer_than_min", e.nearer_than_min}, {"in_front_of_box", e.in_front}};
    }
    out.push_back(std::move(s));
  }
  if (truth) return {{"segments", std::move(out)}, {"truth", truth}};
  return {{"segments", std::move(out)}};
}

}  // namespace

const char* to_string(UnsafeReason r) {
  switch (r) {
    case UnsafeReason::none: return "none";
    case UnsafeReason::collision: return "collision";
    case UnsafeReason::frame_missing: return "frame_missing";
    case UnsafeReason::frame_stale: return "frame_stale";
    case UnsafeReason::frame_size: return "frame_size";
    case UnsafeReason::joint_state: return "joint_state";
    case UnsafeReason::hull_failed: return "hull_failed";
    case UnsafeReason::distance_failed: return "distance_failed";
    case UnsafeReason::camera_blinded: return "camera_blinded";
    case UnsafeReason::camera_moved: return "camera_moved";
    case UnsafeReason::robot_mismatch: return "robot_mismatch";
  }
  return "unknown";
}

std::string to_json_line(const CycleReport& r, bool dump, std::span<const ReportExtra> extra, const ReportTruth* truth,
                         std::span<const ReportLabel> labels, const Engine* cell, MeshSink* geometry) {
  json j;
  j["frame"] = r.frame;
  j["time"] = r.time;
  j["safe"] = r.safe;
  j["reason"] = r.safe ? json(nullptr) : json(r.reason_text);
  j["reason_code"] = to_string(r.reason);
  j["min_distance"] = number_or_null(r.min_distance);
  j["closest"] = r.closest_zone >= 0 ? json{{"zone", r.closest_zone}, {"object", r.closest_object}} : json(nullptr);
  if (r.closest_zone >= 0 && !r.closest_explain.empty())
    j["closest"]["explain"] = explain(r.closest_explain, truth ? truth->closest : nullptr);
  j["collision"] = r.collision ? json{{"config", r.collision_config}, {"zone", r.collision_zone},
                                      {"object", r.collision_object}, {"link", r.collision_link}}
                               : json(nullptr);
  if (r.collision && !r.collision_explain.empty())
    j["collision"]["explain"] = explain(r.collision_explain, truth ? truth->collision : nullptr);
  j["velocity_scale"] = r.velocity_scale;
  j["log_scale"] = r.log_scale;
  j["ssm_speed_mps"] = r.ssm_speed_mps;
  j["counts"] = {{"segments", r.segments},         {"fused", r.fused},
                 {"robot_pieces", r.robot_pieces},  {"known", r.known},
                 {"zones", r.zones},                {"hidden_pixels", r.hidden_pixels},
                 {"robot_pixels", r.robot_pixels},  {"speck_pixels", r.speck_pixels}};
  j["fusion"] = {{"clips", r.fusion_clips},           {"covers", r.fusion_covers},
                 {"known_covers", r.fusion_known_covers}, {"voxel_pruned", r.fusion_voxel_pruned},
                 {"body_boxed", r.fusion_body_boxed}, {"grouped", r.fusion_grouped},
                 {"tried", r.fusion_tried},           {"survived", r.fusion_survived}};
  j["voxels"] = {{"marked", r.voxels_marked}, {"misses", r.voxel_misses}};
  j["budget"] = {{"spent", r.work_spent},
                 {"fallbacks", {{"covers", r.fallbacks.covers}, {"groups", r.fallbacks.groups},
                                {"tests", r.fallbacks.tests}, {"pairs", r.fallbacks.pairs}}}};
  if (!r.camera_shift.empty()) {
    json shift = json::array();
    for (const double g : r.camera_shift) shift.push_back(number_or_null(g));
    j["camera_shift"] = std::move(shift);
  }
  json& stages = j["stage_ms"];
  for (const StageTimes::Step& s : StageTimes::steps) stages[s.name] = r.stage_ms.*s.ms;
  stages["total"] = r.stage_ms.total;
  for (const ReportExtra& e : extra) j[e.key] = number_or_null(e.value);
  for (const ReportLabel& l : labels) j[l.key] = l.value ? json(l.value) : json(nullptr);
  if (dump) {
    json fused = json::array(), known = json::array(), zones = json::array();
    for (const FusedObject& o : r.fused_objects) {
      json m = mesh(o.polytope, geometry);
      m["tuple"] = o.tuple;
      m["cover"] = o.cover;
      m["group"] = o.group;
      const size_t k = fused.size();
      m["robot_piece"] = k < r.robot_piece.size() && r.robot_piece[k];
      if (truth && k < truth->objects.size()) m["class"] = truth->objects[k];
      fused.push_back(std::move(m));
    }
    for (const FusedObject& k : r.known_volumes) known.push_back(mesh(k.polytope, geometry));
    for (const ConvexPolytope& z : r.safety_zones) zones.push_back(mesh(z, geometry));
    j["fused_objects"] = std::move(fused);
    j["known_volumes"] = std::move(known);
    j["safety_zones"] = std::move(zones);
    j["closest_points"] = r.closest_zone >= 0 ? json{point(r.closest_point_zone), point(r.closest_point_object)} : json(nullptr);
    if (cell) j["cell"] = cell_geometry(*cell, geometry);
  }
  return j.dump();
}

}  // namespace cellwatch
