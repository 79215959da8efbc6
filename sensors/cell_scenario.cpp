#include "sensors/cell_scenario.h"

#include <cmath>
#include <set>

#include "sensors/calibration.h"
#include "sensors/config_error.h"
#include "sensors/mesh_file.h"
#include "sensors/pose_config.h"
#include "sensors/sensor_limits.h"

namespace cellwatch {

namespace {

int read_count(const ConfigNode& n, int lo, int hi) {
  const int v = n.as_int();
  if (v < lo || v > hi)
    n.fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + n.text());
  return v;
}

Aabb read_clip_box(const ConfigNode& cell) {
  cell.check_keys({"clip_box"});
  const ConfigNode box = cell["clip_box"];
  box.check_keys({"min", "max"});
  const Vec3 lo = box["min"].as_vec3(), hi = box["max"].as_vec3();
  if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) box.fail("expected min < max on every axis, got " + box.text());
  return Aabb::from_min_max(lo, hi);
}

Intrinsics read_intrinsics(const ConfigNode& s, int width, int height) {
  const ConfigNode fov = s["fov_deg"], k = s["intrinsics"];
  if (fov.exists() && k.exists()) k.fail("give either fov_deg or intrinsics, not both");
  if (fov.exists()) {
    // A single number: horizontal angle, square pixels.
    const std::vector<double> a = fov.is_scalar() ? std::vector<double>{fov.as_double()} : fov.as_doubles(2);
    try {
      return a.size() == 1 ? Intrinsics::from_fov(width, height, a[0])
                           : Intrinsics::from_fov(width, height, a[0], a[1]);
    } catch (const ConfigError& e) {
      fov.fail(std::string(e.what()) + " (" + fov.text() + ")");
    }
  }
  if (!k.exists()) s["fov_deg"].fail("missing (give fov_deg: [horizontal, vertical] or intrinsics: {fx, fy, cx, cy})");
  k.check_keys({"fx", "fy", "cx", "cy"});
  return {k["fx"].as_positive(), k["fy"].as_positive(), k["cx"].as_double(), k["cy"].as_double()};
}

NoiseConfig read_noise(const ConfigNode& n, const std::string& sensor) {
  NoiseConfig c;
  if (!n.exists()) return c;
  n.check_keys({"sigma", "sigma_per_m", "dropout", "outliers", "flying_pixels", "flying_pixel_jump"});
  c.sigma = n.get("sigma", 0.0);
  c.sigma_per_m = n.get("sigma_per_m", 0.0);
  c.dropout = n.get("dropout", 0.0);
  c.outliers = n.get("outliers", 0.0);
  const ConfigNode fly = n["flying_pixels"];
  if (fly.exists()) {
    // true / false, or the probability itself.
    try {
      c.flying_pixels = fly.as_double();
    } catch (const ConfigError&) {
      try {
        c.flying_pixels = fly.as_bool() ? 0.5 : 0.0;
      } catch (const ConfigError&) {
        fly.fail("expected true, false or a probability in [0, 1], got " + fly.text());
      }
    }
  }
  c.flying_pixel_jump = n.get("flying_pixel_jump", c.flying_pixel_jump);
  try {
    validate(c, sensor);
  } catch (const ConfigError& e) {
    n.fail(e.what());
  }
  return c;
}

Sensor read_sensor(const ConfigNode& s, NoiseConfig& noise) {
  s.check_keys({"name", "resolution", "fov_deg", "intrinsics", "depth", "range", "pose", "noise"});
  Sensor::Config c;
  c.name = s["name"].as_string();
  const ConfigNode res = s["resolution"];
  res.as_doubles(2);  // shape check with a clear message
  c.width = read_count(res[0], 1, 16384);
  c.height = read_count(res[1], 1, 16384);
  // Caught here, not as std::bad_alloc after the first frames' work.
  if (const std::string e = sensor_pixels_error(c.width, c.height); !e.empty()) res.fail(e);
  c.intrinsics = read_intrinsics(s, c.width, c.height);
  c.depth_kind = read_depth_kind(s["depth"]);
  read_range(s["range"], c.min_range, c.max_range);
  c.X_WS = read_pose(s["pose"]);
  noise = read_noise(s["noise"], c.name);
  return make_sensor(c, s);
}

LinearMotion read_motion(const ConfigNode& m) {
  if (!m.is_sequence() || m.size() == 0) m.fail("expected a list of {t, position} waypoints, got " + m.text());
  std::vector<double> t;
  std::vector<Vec3> p;
  for (size_t i = 0; i < m.size(); ++i) {
    const ConfigNode w = m[i];
    w.check_keys({"t", "position"});
    t.push_back(w["t"].as_double());
    p.push_back(w["position"].as_vec3());
    if (i > 0 && !(t[i] > t[i - 1]))
      w["t"].fail("waypoint times must increase, got " + w["t"].text() + " after " + m[i - 1]["t"].text());
  }
  return LinearMotion(std::move(t), std::move(p));
}

// The shape map's centre (or the motion) and orientation.
void read_placement(const ConfigNode& shape, const ConfigNode& motion, Mat3& R, LinearMotion& centre) {
  R = shape.has("rpy") ? Pose::from_rpy({}, shape["rpy"].as_vec3()).R : Mat3{};
  if (motion.exists()) {
    centre = read_motion(motion);
    if (shape.has("center"))
      shape["center"].fail("give either center or the object's motion, not both (motion moves the centre)");
  } else {
    centre = LinearMotion(shape["center"].as_vec3());
  }
}

std::vector<Vec3> read_path(const ConfigNode& path) {
  if (!path.is_sequence() || path.size() == 0)
    path.fail("expected a list of [x, y] or [x, y, z] floor points, got " + path.text());
  std::vector<Vec3> out;
  for (size_t i = 0; i < path.size(); ++i) {
    const ConfigNode p = path[i];
    if (p.is_sequence() && p.size() == 2) {
      const auto xy = p.as_doubles(2);
      out.push_back({xy[0], xy[1], 0});
    } else {
      if (!(p.is_sequence() && p.size() == 3)) p.fail("expected [x, y] or [x, y, z], got " + p.text());
      out.push_back(p.as_vec3());
    }
  }
  return out;
}

SceneObject read_object(const ConfigNode& o, int id) {
  static const char* const kinds[] = {"box", "sphere", "cylinder", "capsule", "mesh", "person"};
  o.check_keys({"name", "box", "sphere", "cylinder", "capsule", "mesh", "person", "motion"});
  const std::string name = o["name"].as_string();
  std::string kind;
  for (const char* k : kinds) {
    if (!o.has(k)) continue;
    if (!kind.empty()) o[k].fail("an object has one shape, got " + kind + " and " + k);
    kind = k;
  }
  if (kind.empty()) o.fail("expected one of box, sphere, cylinder, capsule, mesh, person, got " + o.text());
  const ConfigNode s = o[kind];
  const ConfigNode motion = o["motion"];
  if (kind == "person") {
    s.check_keys({"path", "speed", "height", "start"});
    if (motion.exists()) motion.fail("a person walks its path; motion is for rigid objects");
    PersonConfig p;
    p.path = read_path(s["path"]);
    p.speed = s.has("speed") ? s["speed"].as_positive() : p.speed;
    p.height = s.has("height") ? s["height"].as_positive() : p.height;
    p.start = s.get("start", p.start);
    try {
      return SceneObject::person(name, id, p);
    } catch (const ConfigError& e) {
      s.fail(e.what());
    }
  }
  Shape shape;
  if (kind == "box") {
    s.check_keys({"center", "size", "rpy"});
    const ConfigNode size = s["size"];
    const Vec3 v = size.as_vec3();
    if (!(v.x > 0 && v.y > 0 && v.z > 0)) size.fail("expected 3 positive edge lengths, got " + size.text());
    shape = Shape::box(v);
  } else if (kind == "sphere") {
    s.check_keys({"center", "radius", "rpy"});
    shape = Shape::sphere(s["radius"].as_positive());
  } else if (kind == "cylinder") {
    s.check_keys({"center", "radius", "height", "rpy"});
    shape = Shape::cylinder(s["radius"].as_positive(), s["height"].as_positive());
  } else if (kind == "capsule") {
    s.check_keys({"center", "radius", "length", "rpy"});
    shape = Shape::capsule(s["radius"].as_positive(), s["length"].as_non_negative());
  } else {  // mesh
    s.check_keys({"file", "scale", "center", "rpy"});
    Vec3 scale{1, 1, 1};
    const ConfigNode sc = s["scale"];
    if (sc.is_scalar()) {
      const double k = sc.as_positive();
      scale = {k, k, k};
    } else if (sc.exists()) {
      scale = sc.as_vec3();
      if (scale.x == 0 || scale.y == 0 || scale.z == 0) sc.fail("expected non-zero scale factors, got " + sc.text());
    }
    std::shared_ptr<TriangleMesh> mesh;
    try {
      mesh = load_mesh_file(s.resolve_path(s["file"].as_string()), scale);
    } catch (const ConfigError& e) {
      s["file"].fail(e.what());
    }
    // `center` is the centroid: put the mesh frame's origin there.
    const Vec3 c = volume_centroid(*mesh);
    for (Vec3& v : mesh->vertices) v -= c;
    shape = Shape::from_mesh(std::move(mesh));
  }
  Mat3 R;
  LinearMotion centre;
  read_placement(s, motion, R, centre);
  return SceneObject::rigid(name, id, std::move(shape), R, std::move(centre));
}

}  // namespace

CellScenario parse_cell_scenario(const ConfigNode& root, ConfigErrors& errors) {
  CellScenario sc(root);
  sc.path = root.file();
  // Independent parts are read one by one so that every problem is reported, not the first only.
  errors.collect([&] { root.check_keys({"cell", "sensors", "robot", "objects", "run", "engine", "live", "faults"}); });
  errors.collect([&] { sc.clip_box = read_clip_box(root["cell"]); });

  const ConfigNode sensors = root["sensors"];
  errors.collect([&] {
    if (!sensors.is_sequence() || sensors.size() == 0)
      sensors.fail("expected a list of at least one sensor, got " + sensors.text());
  });
  std::set<std::string> names;
  for (size_t i = 0; i < (sensors.is_sequence() ? sensors.size() : 0); ++i)
    errors.collect([&] {
      NoiseConfig noise;
      Sensor s = read_sensor(sensors[i], noise);
      if (!names.insert(s.name()).second) sensors[i]["name"].fail("duplicate sensor name '" + s.name() + "'");
      sc.sensors.push_back(std::move(s));
      sc.noise.push_back(noise);
    });

  errors.collect([&] { sc.live = read_live_topics(root["live"], sc.sensors); });

  const ConfigNode objects = root["objects"];
  errors.collect([&] {
    if (objects.exists() && !objects.is_sequence()) objects.fail("expected a list of objects, got " + objects.text());
  });
  names.clear();
  for (size_t i = 0; i < (objects.is_sequence() ? objects.size() : 0); ++i)
    errors.collect([&] {
      // Ids stay file order: a bad object is reported and the rest keep their numbers.
      SceneObject o = read_object(objects[i], static_cast<int>(sc.objects.size()));
      if (!names.insert(o.name()).second) objects[i]["name"].fail("duplicate object name '" + o.name() + "'");
      sc.objects.push_back(std::move(o));
    });

  errors.collect([&] { sc.faults = FaultSchedule(root["faults"], sc.sensors); });

  const ConfigNode run = root["run"];
  errors.collect([&] { run.check_keys({"frames", "rate_hz", "seed"}); });
  errors.collect([&] { if (run.has("frames")) sc.run.frames = read_count(run["frames"], 1, 100000000); });
  errors.collect([&] { if (run.has("rate_hz")) sc.run.rate_hz = run["rate_hz"].as_positive(); });
  errors.collect([&] { if (run.has("seed")) sc.run.seed = static_cast<uint64_t>(read_count(run["seed"], 0, 2147483647)); });
  return sc;
}

CellScenario parse_cell_scenario(const ConfigNode& root) {
  ConfigErrors errors;
  CellScenario sc = parse_cell_scenario(root, errors);
  errors.throw_if_any();
  return sc;
}

CellScenario load_cell_scenario(const std::string& path) { return parse_cell_scenario(ConfigNode::load_file(path)); }

}  // namespace cellwatch
