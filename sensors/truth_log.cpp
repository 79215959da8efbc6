#include "sensors/truth_log.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>

#include "sensors/config_error.h"
#include "sensors/config_node.h"
#include "sensors/number_text.h"

namespace cellwatch {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "cellwatch-ground-truth-1";

std::string yaml_path(const std::string& dir) { return (fs::path(dir) / "ground_truth.yaml").string(); }
std::string csv_path(const std::string& dir) { return (fs::path(dir) / "ground_truth.csv").string(); }

std::string shape_yaml(const Shape& s) {
  const auto x = [](double v) { return exact_number_text(v); };
  switch (s.type) {
    case ShapeType::box:
      return "{box: [" + x(s.size.x) + ", " + x(s.size.y) + ", " + x(s.size.z) + "]}";
    case ShapeType::sphere:
      return "{sphere: " + x(s.radius) + "}";
    case ShapeType::cylinder:
      return "{cylinder: [" + x(s.radius) + ", " + x(s.length) + "]}";
    case ShapeType::capsule:
      return "{capsule: [" + x(s.radius) + ", " + x(s.length) + "]}";
    case ShapeType::mesh: {
      std::string v, t;
      for (const Vec3& p : s.mesh->vertices) v += (v.empty() ? "" : ", ") + x(p.x) + ", " + x(p.y) + ", " + x(p.z);
      for (const auto& tri : s.mesh->triangles)
        t += (t.empty() ? "" : ", ") + std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " +
             std::to_string(tri[2]);
      return "{mesh: {vertices: [" + v + "], triangles: [" + t + "]}}";
    }
  }
  return "{}";
}

Shape read_shape(const ConfigNode& n) {
  if (!n.is_map() || n.size() != 1) n.fail("expected one of {box|sphere|cylinder|capsule|mesh: ...}, got " + n.text());
  n.check_keys({"box", "sphere", "cylinder", "capsule", "mesh"});
  if (n.has("box")) {
    const auto v = n["box"].as_doubles(3);
    if (!(v[0] > 0 && v[1] > 0 && v[2] > 0)) n["box"].fail("expected 3 sizes > 0, got " + n["box"].text());
    return Shape::box({v[0], v[1], v[2]});
  }
  if (n.has("sphere")) return Shape::sphere(n["sphere"].as_positive());
  if (n.has("cylinder") || n.has("capsule")) {
    const ConfigNode c = n.has("cylinder") ? n["cylinder"] : n["capsule"];
    const auto v = c.as_doubles(2);
    if (!(v[0] > 0 && v[1] >= 0)) c.fail("expected [radius > 0, length >= 0], got " + c.text());
    return n.has("cylinder") ? Shape::cylinder(v[0], v[1]) : Shape::capsule(v[0], v[1]);
  }
  const ConfigNode m = n["mesh"];
  m.check_keys({"vertices", "triangles"});
  auto mesh = std::make_shared<TriangleMesh>();
  const auto v = m["vertices"].as_doubles();
  const auto t = m["triangles"].as_doubles();
  if (v.size() % 3 != 0) m["vertices"].fail("expected x, y, z triples");
  if (t.size() % 3 != 0) m["triangles"].fail("expected index triples");
  for (size_t i = 0; i < v.size(); i += 3) mesh->vertices.push_back({v[i], v[i + 1], v[i + 2]});
  for (size_t i = 0; i < t.size(); i += 3) {
    std::array<int, 3> tri{};
    for (int j = 0; j < 3; ++j) {
      const double k = t[i + static_cast<size_t>(j)];
      if (!(k >= 0 && k < static_cast<double>(mesh->vertices.size()) && k == std::floor(k)))
        m["triangles"].fail("index " + number_text(k) + " is not a vertex");
      tri[static_cast<size_t>(j)] = static_cast<int>(k);
    }
    mesh->triangles.push_back(tri);
  }
  try {
    return Shape::from_mesh(std::move(mesh));
  } catch (const ConfigError& e) {
    m.fail(e.what());
  }
}

}  // namespace

TruthLogWriter::TruthLogWriter(const std::string& dir, std::span<const SceneObject> objects)
    : csv_path_(csv_path(dir)), objects_(objects) {
  std::ofstream yaml(yaml_path(dir), std::ios::trunc);
  yaml << "format: " << kFormat << "\n";
  yaml << "# the objects' parts (shapes in their part frame); ground_truth.csv: frame, time, then per part X_WP as\n"
          "# 12 numbers (rotation row by row, then position), objects and parts in this order\n";
  yaml << "objects:\n";
  for (const SceneObject& o : objects) {
    yaml << "  - name: " << o.name() << "\n    parts:\n";
    for (int p = 0; p < o.part_count(); ++p) yaml << "      - " << shape_yaml(o.part_shape(p)) << "\n";
  }
  if (objects.empty()) yaml << "  []\n";
  if (!yaml) throw ConfigError(yaml_path(dir) + ": cannot write file");
  csv_.open(csv_path_, std::ios::trunc);
  csv_ << "# frame,time, then per part: r00,r01,r02,r10,r11,r12,r20,r21,r22,x,y,z (objects as in ground_truth.yaml)\n";
  if (!csv_) throw ConfigError(csv_path_ + ": cannot write file");
}

void TruthLogWriter::write(int frame, double time) {
  csv_ << frame << ',' << exact_number_text(time);
  for (const SceneObject& o : objects_) {
    o.part_poses(time, poses_);
    for (const Pose& X : poses_) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) csv_ << ',' << exact_number_text(X.R.m[r][c]);
      for (int r = 0; r < 3; ++r) csv_ << ',' << exact_number_text(X.t[r]);
    }
  }
  csv_ << '\n';
  csv_.flush();
  if (!csv_) throw ConfigError(csv_path_ + ": write failed");
}

void remove_truth_log(const std::string& dir) {
  std::error_code ec;
  fs::remove(yaml_path(dir), ec);
  fs::remove(csv_path(dir), ec);
}

bool TruthLog::exists(const std::string& dir) {
  std::error_code ec;
  return fs::exists(yaml_path(dir), ec);
}

TruthLog TruthLog::load(const std::string& dir) {
  TruthLog log;
  const ConfigNode root = ConfigNode::load_file(yaml_path(dir));
  root.check_keys({"format", "objects"});
  if (root["format"].as_string() != kFormat)
    root["format"].fail(std::string("expected ") + kFormat + ", got " + root["format"].text());
  const ConfigNode objects = root["objects"];
  if (!objects.is_sequence()) objects.fail("expected a list of {name, parts}, got " + objects.text());
  for (size_t i = 0; i < objects.size(); ++i) {
    const ConfigNode o = objects[i];
    o.check_keys({"name", "parts"});
    RecordedObject r;
    r.name = o["name"].as_string();
    const ConfigNode parts = o["parts"];
    if (!parts.is_sequence() || parts.size() == 0) parts.fail("expected a non-empty list of shapes, got " + parts.text());
    for (size_t p = 0; p < parts.size(); ++p) r.parts.push_back(read_shape(parts[p]));
    log.parts_ += r.parts.size();
    log.objects_.push_back(std::move(r));
  }
  const std::string path = csv_path(dir);
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::string line;
  int line_no = 0;
  const size_t expected = 2 + 12 * log.parts_;
  std::vector<double> v;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    v.clear();
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      errno = 0;
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
        throw ConfigError(path + ": line " + std::to_string(line_no) + ": expected a finite number, got '" + cell + "'");
      v.push_back(x);
    }
    if (v.size() != expected)
      throw ConfigError(path + ": line " + std::to_string(line_no) + ": expected " + std::to_string(expected) +
                        " values (frame, time, 12 per part), got " + std::to_string(v.size()));
    log.frames_.push_back(static_cast<int>(v[0]));
    for (size_t p = 0; p < log.parts_; ++p) {
      const double* x = v.data() + 2 + 12 * p;
      Pose X;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) X.R.m[r][c] = x[3 * r + c];
      X.t = {x[9], x[10], x[11]};
      log.poses_.push_back(X);
    }
  }
  return log;
}

int TruthLog::find_frame(int frame) const {
  for (size_t k = 0; k < frames_.size(); ++k)
    if (frames_[k] == frame) return static_cast<int>(k);
  return -1;
}

std::span<const Pose> TruthLog::poses(int k) const {
  return std::span<const Pose>(poses_).subspan(static_cast<size_t>(k) * parts_, parts_);
}

}  // namespace cellwatch
