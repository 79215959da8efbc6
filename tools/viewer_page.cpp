#include "tools/viewer_page.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "sensors/config_error.h"
#include "tools/geometry_file.h"
#include "tools/viewer_assets.h"

namespace cellwatch::tools {

namespace {

using nlohmann::json;

// A mesh of the report: its arrays inline, or ids of blocks in the report's geometry file.
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
};
Mesh read_mesh(const json& m, const GeometryFile* geometry, const std::string& where) {
  const json& vertices = m.at("vertices");
  const json& faces = m.at("faces");
  Mesh out;
  if (vertices.is_number_integer() || faces.is_number_integer()) {
    if (!geometry) throw ConfigError(where + ": the mesh refers to a geometry file, but the report's first line names none");
    try {
      out.vertices = geometry->vertices(vertices.get<long>());
      out.faces = geometry->faces(faces.get<long>());
    } catch (const ConfigError& e) {
      throw ConfigError(where + ": " + e.what());  // which line and mesh asked for the block
    }
    return out;
  }
  for (const json& p : vertices) {
    if (!p.is_array() || p.size() != 3) throw ConfigError(where + ".vertices: a vertex is not [x, y, z]: " + p.dump());
    out.vertices.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  }
  for (const json& t : faces) {
    if (!t.is_array() || t.size() != 3) throw ConfigError(where + ".faces: a face is not [i, j, k]: " + t.dump());
    out.faces.push_back({t[0].get<int>(), t[1].get<int>(), t[2].get<int>()});
  }
  return out;
}

// Millimetre integers: the page draws, it does not measure, and they keep it a third of the size.
json compact_mesh(const json& m, const GeometryFile* geometry, const std::string& where) {
  const Mesh mesh = read_mesh(m, geometry, where);
  json v = json::array(), f = json::array();
  for (const Vec3& p : mesh.vertices)
    for (const double x : {p.x, p.y, p.z}) v.push_back(std::lround(x * 1000));
  const long n = static_cast<long>(mesh.vertices.size());
  for (const auto& t : mesh.faces)
    for (const int k : t) {
      if (k < 0 || k >= n)
        throw ConfigError(where + ".faces: index " + std::to_string(k) + " is outside the " + std::to_string(n) + " vertices");
      f.push_back(k);
    }
  return {{"v", std::move(v)}, {"f", std::move(f)}};
}

json meshes(const json& line, const char* key, const GeometryFile* geometry, const std::string& where) {
  json out = json::array();
  const json& list = line.at(key);
  for (size_t i = 0; i < list.size(); ++i)
    out.push_back(compact_mesh(list[i], geometry, where + ": " + key + "[" + std::to_string(i) + "]"));
  return out;
}

json pick(const json& object, std::initializer_list<const char*> keys) {
  if (!object.is_object()) return nullptr;
  json out = json::object();
  for (const char* k : keys)
    if (object.contains(k)) out[k] = object[k];
  return out;
}

// What the page shows of one cycle: its verdict and numbers, and its geometry (explanations left out).
json page_cycle(const json& line, const GeometryFile* geometry, const std::string& where) {
  if (!line.contains("fused_objects") || !line.contains("safety_zones"))
    throw ConfigError(where + ": no geometry in the line (write the report with `cellwatch run ... --dump`)");
  json c;
  for (const char* key : {"frame", "time", "safe", "reason_code", "reason", "min_distance", "velocity_scale", "pseudo_objects",
                          "closest_points"})
    c[key] = line.value(key, json(nullptr));
  c["closest"] = pick(line.value("closest", json(nullptr)), {"zone", "object"});
  c["collision"] = pick(line.value("collision", json(nullptr)), {"config", "zone", "object", "link"});
  c["counts"] = pick(line.value("counts", json(nullptr)), {"fused", "known", "zones"});
  json fused = json::array();
  const json& objects = line.at("fused_objects");
  for (size_t j = 0; j < objects.size(); ++j) {
    json m = compact_mesh(objects[j], geometry, where + ": fused_objects[" + std::to_string(j) + "]");
    if (objects[j].contains("class")) m["class"] = objects[j]["class"];
    m["cover"] = objects[j].value("cover", false);
    fused.push_back(std::move(m));
  }
  c["fused"] = std::move(fused);
  c["known"] = meshes(line, "known_volumes", geometry, where);
  c["zones"] = meshes(line, "safety_zones", geometry, where);
  return c;
}

json page_cell(const json& cell, const GeometryFile* geometry, const std::string& where) {
  json sensors = json::array();
  for (const json& s : cell.at("sensors")) {
    json out = pick(s, {"name", "position", "rotation", "width", "height", "max_range"});
    out["frustum"] = compact_mesh(s.at("frustum"), geometry, where + ": cell.sensors." + s.value("name", "?") + ".frustum");
    sensors.push_back(std::move(out));
  }
  return {{"clip_box", cell.at("clip_box")},
          {"surveilled_space", compact_mesh(cell.at("surveilled_space"), geometry, where + ": cell.surveilled_space")},
          {"sensors", std::move(sensors)}};
}

// JSON inside a <script> element: '<' occurs only within strings, where \u003c is the same text,
// so no "</script" or "<!--" can end or bend the element.
std::string script_json(const json& j) {
  const std::string s = j.dump();
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    if (ch == '<') out += "\\u003c";
    else out += ch;
  }
  return out;
}

// Code is inserted as it is; it must not hold what would end its element.
std::string_view checked_script(std::string_view code, const char* name) {
  std::string lower(code);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (lower.find("</script") != std::string::npos || lower.find("<!--") != std::string::npos)
    throw std::logic_error(std::string("cellwatch view: ") + name + " holds </script or <!--; it cannot be inlined");
  return code;
}

// The template's text before `marker`, from `from` on; `from` moves past the marker.
std::string_view until(std::string_view page, std::string_view marker, size_t& from) {
  const size_t at = page.find(marker, from);
  if (at == std::string_view::npos) throw std::logic_error("cellwatch view: the page template lacks " + std::string(marker));
  const std::string_view part = page.substr(from, at - from);
  from = at + marker.size();
  return part;
}

}  // namespace

ViewerPage::ViewerPage(Config config) : config_(config) {
  if (config_.every < 1) throw ConfigError("--every " + std::to_string(config_.every) + ": must be at least 1");
}

ViewerPage::Written ViewerPage::write(const std::string& report_path, const std::string& html_path) const {
  std::ifstream in(report_path);
  if (!in) throw ConfigError(report_path + ": cannot read the report");
  const std::string_view page = viewer_assets::page();
  const std::string_view license = viewer_assets::three_license();
  if (license.find("--") != std::string_view::npos) throw std::logic_error("cellwatch view: three.js's LICENSE holds --");
  const std::string_view three = checked_script(viewer_assets::three(), "three.module.min.js");
  const std::string_view script = checked_script(viewer_assets::script(), "viewer.js");

  std::ofstream out(html_path, std::ios::binary);
  if (!out) throw ConfigError(html_path + ": cannot write the page");
  size_t from = 0;
  out << until(page, "/*CELLWATCH:THREE_LICENSE*/", from) << license;
  out << until(page, "/*CELLWATCH:THREE*/", from) << three;
  out << until(page, "/*CELLWATCH:DATA*/", from) << "{\"source\":" << script_json(report_path) << ",\"cycles\":[";

  Written w;
  json cell;
  std::optional<GeometryFile> geometry;  // named by the first line of a report written with --dump
  std::string text;
  long line_number = 0;
  int in_window = 0;  // cycles at or after the start frame
  while (std::getline(in, text)) {
    ++line_number;
    if (text.empty()) continue;
    const std::string where = report_path + ":" + std::to_string(line_number);
    try {
      const json line = json::parse(text);
      if (!line.is_object()) throw ConfigError(where + ": not a JSON object");
      if (line.contains("geometry") && !geometry) {
        const std::filesystem::path dir = std::filesystem::path(report_path).parent_path();
        geometry.emplace((dir / line["geometry"].get<std::string>()).string());
      }
      const GeometryFile* g = geometry ? &*geometry : nullptr;
      if (line.contains("cell") && cell.is_null()) cell = page_cell(line["cell"], g, where);
      if (!line.value("pseudo_objects", json(nullptr)).is_null()) w.truth = true;
      if (line.at("frame").get<long>() < config_.start) continue;
      if (config_.frames >= 0 && in_window >= config_.frames) break;
      if (in_window++ % config_.every != 0) continue;
      out << (w.cycles++ ? "," : "") << script_json(page_cycle(line, g, where));
    } catch (const json::exception& e) {
      throw ConfigError(where + ": " + e.what());
    }
  }
  if (w.cycles == 0)
    throw ConfigError(report_path + ": no cycle to show" +
                      (line_number > 0 ? " at or after frame " + std::to_string(config_.start) : std::string(" (the report is empty)")));
  w.cell = !cell.is_null();
  out << "],\"cell\":" << script_json(cell) << ",\"truth\":" << (w.truth ? "true" : "false") << "}";
  out << until(page, "/*CELLWATCH:VIEWER*/", from) << script << page.substr(from);
  out.flush();
  if (!out) throw ConfigError(html_path + ": cannot write the page");
  w.bytes = static_cast<std::size_t>(out.tellp());
  return w;
}

}  // namespace cellwatch::tools
