// A report's lines as JSON, a dumped report's meshes put back inline ({"vertices": [[x,y,z],...], "faces": [[i,j,k],...]})
// from its geometry file (tools/geometry_file.h), so a test reads every report the same way.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "tools/geometry_file.h"

namespace cellwatch::testing {

inline void inline_mesh(nlohmann::json& m, const tools::GeometryFile& g) {
  if (!m["vertices"].is_number_integer()) return;
  nlohmann::json v = nlohmann::json::array(), f = nlohmann::json::array();
  for (const Vec3& p : g.vertices(m["vertices"].get<long>())) v.push_back({p.x, p.y, p.z});
  for (const auto& t : g.faces(m["faces"].get<long>())) f.push_back({t[0], t[1], t[2]});
  m["vertices"] = std::move(v);
  m["faces"] = std::move(f);
}

// Every mesh of `lines` (the report at `report_path`) inline; the first line's "geometry" (the
// file's name, which differs between otherwise equal reports) is removed.
inline void inline_geometry(std::vector<nlohmann::json>& lines, const std::string& report_path) {
  std::optional<tools::GeometryFile> g;
  for (nlohmann::json& line : lines) {
    if (line.contains("geometry")) {
      g.emplace((std::filesystem::path(report_path).parent_path() / line["geometry"].get<std::string>()).string());
      line.erase("geometry");
    }
    if (!g) continue;
    for (const char* key : {"fused_objects", "known_volumes", "safety_zones"})
      if (line.contains(key))
        for (nlohmann::json& m : line[key]) inline_mesh(m, *g);
    if (line.contains("cell")) {
      inline_mesh(line["cell"]["surveilled_space"], *g);
      for (nlohmann::json& s : line["cell"]["sensors"]) inline_mesh(s["frustum"], *g);
    }
  }
}

// The report's lines, its meshes inline.
inline std::vector<nlohmann::json> read_report_lines(const std::string& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path);
  for (std::string text; std::getline(in, text);)
    if (!text.empty()) lines.push_back(nlohmann::json::parse(text));
  inline_geometry(lines, path);
  return lines;
}

}  // namespace cellwatch::testing
