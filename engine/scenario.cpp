#include "engine/scenario.h"

#include <algorithm>
#include <cmath>

#include "sensors/config_error.h"

namespace cellwatch {

namespace {

// A margin "m" or "[m, m_per_m]".
bool read_margin(const ConfigNode& node, float& m, float& per_m) {
  if (!node.exists()) return false;
  if (node.is_sequence()) {
    const auto v = node.as_doubles(2);
    if (v[0] < 0 || v[1] < 0 || v[1] >= 1) node.fail("expected [metres >= 0, per metre in [0, 1)], got " + node.text());
    m = static_cast<float>(v[0]);
    per_m = static_cast<float>(v[1]);
  } else {
    m = static_cast<float>(node.as_non_negative());
    per_m = 0;
  }
  return true;
}

VelocityLimit::Config read_velocity(const ConfigNode& v) {
  VelocityLimit::Config c;
  if (!v.exists()) return c;
  v.check_keys({"stop_distance", "full_speed_distance", "max_scale_rate", "max_speed", "human_speed",
                "reaction_time", "stopping_time", "braking_deceleration", "intrusion_distance",
                "human_uncertainty", "robot_uncertainty"});
  c.stop_distance = v.get("stop_distance", c.stop_distance);
  c.full_speed_distance = v.get("full_speed_distance", c.full_speed_distance);
  c.max_scale_rate = v.get("max_scale_rate", c.max_scale_rate);
  c.max_speed = v.get("max_speed", c.max_speed);
  c.human_speed = v.get("human_speed", c.human_speed);
  c.reaction_time = v.get("reaction_time", c.reaction_time);
  c.stopping_time = v.get("stopping_time", c.stopping_time);
  c.braking_deceleration = v.get("braking_deceleration", c.braking_deceleration);
  c.intrusion_distance = v.get("intrusion_distance", c.intrusion_distance);
  c.human_uncertainty = v.get("human_uncertainty", c.human_uncertainty);
  c.robot_uncertainty = v.get("robot_uncertainty", c.robot_uncertainty);
  try {
    VelocityLimit check(c);
  } catch (const ConfigError& e) {
    v.fail(e.what());
  }
  return c;
}

}  // namespace

EngineConfig make_engine_config(const CellScenario& cell, const std::optional<RobotConfig>& robot) {
  const ConfigNode e = cell.engine;
  e.check_keys({"noise_sigmas", "noise_margin", "match_sigmas", "calibration_error", "known_margin", "filters",
                "segmentation", "footprint", "reduce_points", "known_hull_slack", "hull_block", "invalid_pixels", "max_frame_age", "max_clips",
                "threads", "known_tolerance", "velocity", "known_objects", "static_link_zones", "known_extent",
                "voxel_size", "merge_fragments", "swept_zones", "sweep_tolerance", "integrity", "pool"});
  EngineConfig c;
  for (const Sensor& s : cell.sensors) c.sensors.push_back(s.config());
  c.clip_box = cell.clip_box;
  if (robot) {
    c.robot = robot->model;
    c.X_WB = robot->X_WB;
    c.safety_margin = robot->safety_margin;
  }

  SensorStage::Config base;
  const ConfigNode filters = e["filters"];
  filters.check_keys({"mean", "flying_pixels", "speck_pixels"});
  base.mean_filter = filters.get("mean", false);
  base.reject_flying_pixels = filters.get("flying_pixels", false);
  base.speck_pixels = filters.get("speck_pixels", base.speck_pixels);
  if (base.speck_pixels < 0) filters["speck_pixels"].fail("expected an integer >= 0");
  const ConfigNode seg = e["segmentation"];
  seg.check_keys({"depth_jump", "depth_jump_per_m"});
  base.segmentation.jump_abs = static_cast<float>(seg.has("depth_jump") ? seg["depth_jump"].as_non_negative() : 0.1);
  base.segmentation.jump_rel =
      static_cast<float>(seg.has("depth_jump_per_m") ? seg["depth_jump_per_m"].as_non_negative() : 0.02);
  const ConfigNode fp = e["footprint"];
  fp.check_keys({"dilate", "slope"});
  base.dilate_footprints = fp.get("dilate", true);
  base.footprint_slope = fp.has("slope") ? fp["slope"].as_non_negative() : 1.0;
  base.hull.reduce_points = e.get("reduce_points", true);
  if (e.has("known_hull_slack")) base.known_hull_slack = e["known_hull_slack"].as_non_negative();
  base.hull.block = e.get("hull_block", 0);
  if (base.hull.block < 0) e["hull_block"].fail("expected an integer >= 0 (0: automatic)");
  const std::string invalid = e.get("invalid_pixels", "occupied");
  if (invalid != "occupied" && invalid != "empty")
    e["invalid_pixels"].fail("expected occupied or empty, got " + invalid);
  base.invalid_is_empty = invalid == "empty";

  const double noise_sigmas = e.has("noise_sigmas") ? e["noise_sigmas"].as_non_negative() : 3.0;
  const double match_sigmas = e.has("match_sigmas") ? e["match_sigmas"].as_non_negative() : 3.0;
  const double calibration = e.has("calibration_error") ? e["calibration_error"].as_non_negative() : 0.01;
  float nm = 0, nm_per_m = 0, km = 0, km_per_m = 0;
  const bool explicit_noise = read_margin(e["noise_margin"], nm, nm_per_m);
  const bool explicit_known = read_margin(e["known_margin"], km, km_per_m);
  // Camera integrity's reference tolerance: reference_sigmas of each sensor's noise whatever
  // noise_sigmas (EngineConfig::integrity_tolerance); an explicit noise margin is used as given.
  const ConfigNode g = e["integrity"];
  const double reference_sigmas =
      g.exists() && !g.is_scalar() && g.has("reference_sigmas") ? g["reference_sigmas"].as_non_negative() : 3.0;
  c.sensor_stages.clear();
  c.integrity_tolerance.clear();
  for (size_t i = 0; i < cell.sensors.size(); ++i) {
    SensorStage::Config s = base;
    // A mean over at least 4 valid pixels halves the standard deviation.
    const double filter = base.mean_filter ? 0.5 : 1.0;
    const double sigma = filter * cell.noise[i].sigma, sigma_per_m = filter * cell.noise[i].sigma_per_m;
    s.noise_margin = explicit_noise ? nm : static_cast<float>(noise_sigmas * sigma);
    s.noise_margin_per_m = explicit_noise ? nm_per_m : static_cast<float>(noise_sigmas * sigma_per_m);
    s.known_margin = explicit_known ? km : static_cast<float>(s.noise_margin + match_sigmas * sigma + calibration);
    s.known_margin_per_m = explicit_known ? km_per_m : static_cast<float>(s.noise_margin_per_m + match_sigmas * sigma_per_m);
    // Rounded through float like the noise margin: at reference_sigmas = noise_sigmas the same tolerance.
    c.integrity_tolerance.push_back(
        explicit_noise ? EngineConfig::ReferenceTolerance{nm, nm_per_m}
                       : EngineConfig::ReferenceTolerance{static_cast<float>(reference_sigmas * sigma),
                                                          static_cast<float>(reference_sigmas * sigma_per_m)});
    if (base.mean_filter) {
      // Edge-preserving: neighbours beyond the noise band do not mix into a pixel.
      s.mean.gate_abs = static_cast<float>(3 * cell.noise[i].sigma + 0.01);
      s.mean.gate_rel = static_cast<float>(3 * cell.noise[i].sigma_per_m);
    }
    c.sensor_stages.push_back(s);
  }
  if (c.sensor_stages.empty()) c.sensor_stages.push_back(base);

  c.max_frame_age = e.has("max_frame_age") ? e["max_frame_age"].as_positive() : c.max_frame_age;
  c.fusion.max_clips = e.get("max_clips", c.fusion.max_clips);
  if (e.has("voxel_size")) c.voxel_size = e["voxel_size"].as_non_negative();
  c.fragment_groups.merge = e.get("merge_fragments", c.fragment_groups.merge);
  if (c.fusion.max_clips < 1) e["max_clips"].fail("expected an integer >= 1");
  if (const ConfigNode pool = e["pool"]; pool.exists()) {
    // One block size for every sensor, or a list with one per sensor.
    const bool each = pool.is_sequence();
    if (each && pool.size() != cell.sensors.size())
      pool.fail("expected one block size per sensor (" + std::to_string(cell.sensors.size()) + "), got " +
                std::to_string(pool.size()));
    for (size_t i = 0; i < cell.sensors.size(); ++i) {
      const ConfigNode k = each ? pool[i] : pool;
      const int block = k.as_int();
      if (const std::string why = cell.sensors[i].pool_error(block); !why.empty())
        k.fail("sensor '" + cell.sensors[i].name() + "': " + why);
      c.sensor_stages[i].pool = block;
    }
  }
  c.threads = e.get("threads", 0);
  if (c.threads < 0) e["threads"].fail("expected an integer >= 0");
  c.known_tolerance = e.has("known_tolerance") ? e["known_tolerance"].as_non_negative() : 1e-6;
  c.velocity = read_velocity(e["velocity"]);
  c.static_link_zones = e.get("static_link_zones", false);
  c.swept_zones = e.get("swept_zones", c.swept_zones);
  if (g.exists()) {
    if (g.is_scalar()) {
      c.integrity.enabled = g.as_bool();
    } else {
      g.check_keys({"enabled", "learn_frames", "blinded_fraction", "mismatch_pixels", "mismatch_fraction", "shift_gain",
                    "shift_fraction", "stride", "reference_sigmas"});
      CameraIntegrity::Config& i = c.integrity;
      i.enabled = g.get("enabled", i.enabled);
      i.learn_frames = g.get("learn_frames", i.learn_frames);
      if (i.learn_frames < 1 || i.learn_frames > 255) g["learn_frames"].fail("expected an integer in [1, 255]");
      if (g.has("blinded_fraction")) i.blinded_fraction = g["blinded_fraction"].as_positive();
      if (!(i.blinded_fraction <= 1)) g["blinded_fraction"].fail("expected a fraction in (0, 1]");
      i.mismatch_pixels = g.get("mismatch_pixels", i.mismatch_pixels);
      if (i.mismatch_pixels < 1) g["mismatch_pixels"].fail("expected an integer >= 1");
      if (g.has("mismatch_fraction")) i.mismatch_fraction = g["mismatch_fraction"].as_non_negative();
      if (!(i.mismatch_fraction <= 1)) g["mismatch_fraction"].fail("expected a fraction in [0, 1]");
      if (g.has("shift_gain")) i.shift_gain = g["shift_gain"].as_non_negative();
      if (g.has("shift_fraction")) i.shift_fraction = g["shift_fraction"].as_non_negative();
      i.stride = g.get("stride", i.stride);
      if (i.stride < 1) g["stride"].fail("expected an integer >= 1");
    }
  }
  if (e.has("sweep_tolerance")) c.sweep_tolerance = e["sweep_tolerance"].as_positive();
  if (e.has("known_extent")) {
    const ConfigNode k = e["known_extent"];
    c.known_extent = k.is_scalar() && (k.as_string() == "inf" || k.as_string() == ".inf") ? INFINITY : k.as_positive();
  }

  // Known static objects, by name from the objects section.
  const ConfigNode known = e["known_objects"];
  if (known.exists() && !known.is_sequence()) known.fail("expected a list of object names, got " + known.text());
  for (size_t k = 0; k < known.size(); ++k) {
    const std::string name = known[k].as_string();
    const SceneObject* object = nullptr;
    for (const SceneObject& o : cell.objects)
      if (o.name() == name) object = &o;
    if (!object) known[k].fail("no object named '" + name + "' in the objects section");
    const auto& positions = object->centre_motion().positions();
    const bool moves = std::any_of(positions.begin(), positions.end(), [&](const Vec3& p) { return !(p == positions[0]); });
    if (object->is_person() || moves)
      known[k].fail("object '" + name + "' moves: known objects must be static");
    std::vector<Pose> poses;
    object->part_poses(0, poses);
    for (int part = 0; part < object->part_count(); ++part)
      c.known_objects.push_back({name, object->part_shape(part), poses[static_cast<size_t>(part)]});
  }
  return c;
}

Scenario load_scenario(const std::string& path) {
  // Every section is read even when an earlier one failed, and every problem is reported at once.
  ConfigErrors errors;
  CellScenario cell = parse_cell_scenario(ConfigNode::load_file(path), errors);
  std::optional<RobotConfig> robot;
  if (cell.robot.exists()) errors.collect([&] { robot.emplace(load_robot_config(cell.robot)); });
  EngineConfig engine;
  errors.collect([&] { engine = make_engine_config(cell, robot); });
  errors.throw_if_any();
  return {std::move(cell), std::move(robot), std::move(engine)};
}

std::unique_ptr<Engine> make_engine(Scenario& sc, const std::string& file, int threads, bool dump) {
  if (threads >= 0) sc.engine.threads = threads;
  sc.engine.report_known_volumes = dump;
  try {
    return std::make_unique<Engine>(sc.engine);
  } catch (const ConfigError& e) {
    throw ConfigError(file + ": " + e.what());
  }
}

}  // namespace cellwatch
