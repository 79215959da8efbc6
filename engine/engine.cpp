#include "engine/engine.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>

#include "kernels/convex_hull.h"
#include "robot/robot_model.h"
#include "robot/robot_scene.h"
#include "robot/safety_zones.h"
#include "robot/trajectory.h"
#include "sensors/config_error.h"
#include "sensors/number_text.h"
#include "sensors/image.h"
#include "sensors/surveilled_space.h"

namespace cellwatch {

namespace {

using Clock = std::chrono::steady_clock;

// Index of the first value that is not finite; v.size() when all are.
size_t first_non_finite(std::span<const double> v) {
  return static_cast<size_t>(std::find_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }) - v.begin());
}

std::string margin_text(double m, double per_m) {
  return number_text(m) + " m + " + number_text(per_m) + " x range";
}

// A bound on how far any point of the robot can be from its base origin: chained joint offsets
// (plus prismatic strokes) and each link's hull radius.
double robot_reach(const RobotModel& m) {
  std::vector<double> link_reach(m.link_count(), 0.0);
  double reach = 0;
  for (int l = 0; l < m.link_count(); ++l) {
    const Link& link = m.link(l);
    if (link.parent_joint >= 0) {
      const Joint& j = m.joint(link.parent_joint);
      const double stroke = j.type == JointType::prismatic ? std::max(std::fabs(j.lower), std::fabs(j.upper)) : 0.0;
      link_reach[l] = link_reach[j.parent_link] + norm(j.origin.t) + stroke + norm(j.child_offset.t);
    }
    reach = std::max(reach, link_reach[l] + link.hull_radius);
  }
  return reach;
}

// The largest range at which the sensor can see a point of the robot (or of `box` without one).
double farthest_range(const Sensor& s, const Aabb& box, const RobotModel* robot, const Pose& X_WB) {
  double far = 0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner{(c & 1) ? box.max.x : box.min.x, (c & 2) ? box.max.y : box.min.y, (c & 4) ? box.max.z : box.min.z};
    far = std::max(far, norm(corner - s.origin_W()));
  }
  if (robot) far = std::min(far, norm(X_WB.t - s.origin_W()) + robot_reach(*robot));
  return far;
}

std::vector<Sensor> make_sensors(const std::vector<Sensor::Config>& configs) {
  if (configs.empty()) throw ConfigError("engine: no sensors configured");
  std::vector<Sensor> sensors;
  sensors.reserve(configs.size());
  for (const auto& c : configs) sensors.emplace_back(c);
  return sensors;
}

// Sensor i's stage settings: one entry for all sensors, or one per sensor (checked by watched_sensors).
const SensorStage::Config& stage_config(const EngineConfig& config, size_t i) {
  return config.sensor_stages.size() == 1 ? config.sensor_stages[0] : config.sensor_stages[i];
}

// Each camera as its stage watches it (SensorStage::Config::pool: in k x k blocks).
std::vector<Sensor> watched_sensors(const std::vector<Sensor>& cameras, const EngineConfig& config) {
  const size_t n = cameras.size(), settings = config.sensor_stages.size();
  if (settings != 1 && settings != n)
    throw ConfigError("engine: " + number_text(settings) + " sensor stage settings for " + number_text(n) +
                      " sensors (give one for all, or one per sensor)");
  std::vector<Sensor> watched;
  watched.reserve(n);
  for (size_t i = 0; i < n; ++i) watched.push_back(cameras[i].pooled(stage_config(config, i).pool));
  return watched;
}

}  // namespace

struct Engine::Impl {
  EngineConfig config;
  // As configured (the frames' resolution), and as watched: a camera its stage pools
  // (SensorStage::Config::pool) in blocks. Frames, virtual images and camera integrity are at the
  // cameras' resolution; the stages' results, the surveilled space and the hulls at the watched one.
  std::vector<Sensor> cameras;
  std::vector<Sensor> sensors;
  SurveilledSpace space;
  std::vector<std::unique_ptr<SensorStage>> stages;
  std::vector<std::unique_ptr<CameraIntegrity>> integrity;
  std::vector<SensorStage::Output> outputs;
  std::vector<SensorStage::Status> status;
  std::vector<std::array<double, 3>> sensor_ms;  // per sensor: virtual image, integrity, stage

  std::unique_ptr<RobotScene> robot_scene;
  // Virtual images of the static known objects, rendered once (ids after the robot's links).
  std::vector<DepthImage> static_depth;
  std::vector<IdImage> static_ids;
  std::unique_ptr<SafetyZoneGenerator> zone_generator;
  std::vector<DepthImage> virtual_depth;
  std::vector<IdImage> virtual_links;
  // Per sensor: whichever thread renders its virtual image, the render's lists are the sensor's.
  std::vector<RenderScratch> render_scratch;
  JointConfigurations configurations;
  SafetyZones zones;
  int zone_failed = -1;  // the swept zone that failed in this cycle's zone task (-1: none)

  Fusion fusion, known_fusion;
  WorkBudget work;  // the cycle's geometric operations, shared by fusion, groups and distances
  KnownSpace known_space;
  FragmentGroups groups;
  std::unique_ptr<VoxelOccupancy> voxels;
  CollisionCheck collision;
  ObjectAttribution attribution;
  std::vector<ObjectAttribution::SensorView> attribution_views;
  VelocityLimit velocity;
  ReusableList<FusedObject> fused, known, known_one;  // known: per-body known volumes, for the report
  std::vector<int> known_ids;
  // The known bodies as boxes grown by known_extent (CollisionCheck: hidden space farther from
  // every body stays an obstacle): robot links in their frames (posed at q_now each cycle), then
  // the static known objects (world frame). Empty with an infinite known_extent.
  std::vector<int> body_links;
  std::vector<ConvexPolytope> link_bodies_L;  // per entry of body_links
  std::vector<ConvexPolytope> bodies;         // world frame: links, then known objects
  std::vector<Pose> X_WL;
  std::vector<std::span<const ShadowHull>> hull_views, known_views;
  tbb::task_arena arena;

  CycleReport report;
  long frame = 0;
  double last_time = std::numeric_limits<double>::quiet_NaN();

  explicit Impl(EngineConfig c)
      : config(std::move(c)),
        cameras(make_sensors(config.sensors)),
        sensors(watched_sensors(cameras, config)),
        space(sensors, config.clip_box),
        fusion(config.fusion),
        known_fusion(config.fusion),
        work(config.fusion.max_clips),
        known_space({.tolerance = config.known_tolerance}),
        groups(config.fragment_groups),
        collision(),
        velocity(config.velocity),
        arena(config.threads > 0 ? config.threads : tbb::task_arena::automatic) {
    const int n = static_cast<int>(sensors.size());
    const size_t tolerances = config.integrity_tolerance.size();
    if (tolerances > 1 && static_cast<int>(tolerances) != n)
      throw ConfigError("engine: " + number_text(tolerances) + " integrity tolerances for " + number_text(n) +
                        " sensors (give none, one for all, or one per sensor)");
    for (int i = 0; i < n; ++i) {
      const SensorStage::Config& sc = stage_config(config, static_cast<size_t>(i));
      if (!(sc.noise_margin >= 0) || !(sc.noise_margin_per_m >= 0 && sc.noise_margin_per_m < 1))
        throw ConfigError("engine: sensor " + sensors[i].name() + ": noise margin must be >= 0 (per metre in [0, 1)), got " +
                          number_text(sc.noise_margin) + " + " + number_text(sc.noise_margin_per_m) + "/m");
      if (config.robot) {
        const std::string& name = sensors[i].name();
        if (!(sc.known_margin > sc.noise_margin) || !(sc.known_margin_per_m >= sc.noise_margin_per_m))
          throw ConfigError("engine: sensor " + name + ": known margin " + margin_text(sc.known_margin, sc.known_margin_per_m) +
                            " must exceed the noise margin " + margin_text(sc.noise_margin, sc.noise_margin_per_m) +
                            " at every range, or the robot's own pixels are not recognised as the robot");
        const double far = farthest_range(sensors[i], space.bounds(), config.robot.get(), config.X_WB);
        const double known_far = sc.known_margin + sc.known_margin_per_m * far;
        if (!(config.safety_margin > known_far))
          throw ConfigError("robot.safety_margin " + number_text(config.safety_margin) + " m must exceed sensor " +
                            name + "'s known margin, " + number_text(known_far, 3) + " m at " + number_text(far, 3) +
                            " m, the farthest the robot can be (the zones must reach beyond what the known volumes "
                            "may hide)");
      }
      stages.push_back(std::make_unique<SensorStage>(sensors[i], i, space.bounds(), sc));
      const EngineConfig::ReferenceTolerance tol =
          tolerances == 0 ? EngineConfig::ReferenceTolerance{sc.noise_margin, sc.noise_margin_per_m}
                          : config.integrity_tolerance[tolerances == 1 ? 0 : i];
      integrity.push_back(std::make_unique<CameraIntegrity>(cameras[i], config.integrity, tol.margin, tol.margin_per_m,
                                                            sc.known_margin, sc.known_margin_per_m));
    }
    outputs.resize(n);
    status.resize(n);
    sensor_ms.resize(n);
    hull_views.resize(n);
    if (config.voxel_size > 0) {
      voxels = std::make_unique<VoxelOccupancy>(VoxelOccupancy::Config{.voxel = config.voxel_size});
      voxels->reset(space.bounds(), n);
    } else if (!(config.voxel_size == 0)) {
      throw ConfigError("engine: voxel_size must be >= 0 (0: off), got " + number_text(config.voxel_size));
    }
    known_views.resize(n);
    if (!(config.max_frame_age > 0))
      throw ConfigError("engine: max_frame_age must be > 0, got " + number_text(config.max_frame_age));
    if (config.robot) {
      robot_scene = std::make_unique<RobotScene>(*config.robot, config.X_WB);
      zone_generator = std::make_unique<SafetyZoneGenerator>(
          *config.robot, SafetyZoneOptions{.margin = config.safety_margin,
                                           .sweep_tolerance = config.sweep_tolerance,
                                           .static_links = config.static_link_zones});
    }
    if (!config.known_objects.empty()) {
      RaycastScene scene;
      const int first_id = config.robot ? config.robot->link_count() : 0;
      for (size_t k = 0; k < config.known_objects.size(); ++k) {
        const KnownObject& o = config.known_objects[k];
        if (!scene.set_pose(o.shape.add_to(scene, first_id + static_cast<int>(k)), o.X_WO))
          throw ConfigError("engine: known object " + o.name + ": the pose is not a rigid transform");
      }
      scene.commit();
      static_depth.resize(n);
      static_ids.resize(n);
      for (int i = 0; i < n; ++i) scene.render(cameras[i], static_depth[i], static_ids[i]);
    }
    if (!(config.known_extent > 0))
      throw ConfigError("engine: known_extent must be > 0, got " + number_text(config.known_extent));
    if (std::isfinite(config.known_extent)) {
      if (config.robot && !(config.known_extent > config.safety_margin))
        throw ConfigError("engine.known_extent " + number_text(config.known_extent) +
                          " m must exceed robot.safety_margin " + number_text(config.safety_margin) +
                          " m, or the robot's own unexplained shadow touches its zones");
      if (config.robot) {
        const RobotModel& m = *config.robot;
        X_WL.resize(m.link_count());
        for (int l = 0; l < m.link_count(); ++l) {
          if (!m.link(l).has_geometry()) continue;
          body_links.push_back(l);
          link_bodies_L.push_back(ConvexPolytope::box(m.link(l).hull.bounds().inflated(config.known_extent)));
        }
      }
      bodies = link_bodies_L;
      for (const KnownObject& o : config.known_objects) {
        const Aabb b = o.shape.bounds().inflated(config.known_extent);
        bodies.push_back(ConvexPolytope::box(o.X_WO * Pose::translation(b.center()), b.size()));
      }
    }
    virtual_depth.resize(n);
    virtual_links.resize(n);
    render_scratch.resize(n);
    report.camera_shift.reserve(n);
    for (auto* v : {&report.segments, &report.hidden_pixels, &report.robot_pixels, &report.speck_pixels,
                    &report.fusion_tried, &report.fusion_survived})
      v->reserve(n);
    report.collision_explain.reserve(n);
    report.closest_explain.reserve(n);
    report.reason_text.reserve(512);
  }

  // The cycle's wall clock: each step's share is the time since the previous lap.
  Clock::time_point cycle_start, lap_start;
  double lap() {
    const auto now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - lap_start).count();
    lap_start = now;
    return ms;
  }

  // Marks the cycle unsafe with the reason; returns false (for `return fail(...)` in the steps).
  // The text is written piece by piece (strings and numbers) into the report's reserved buffer, so
  // that an unsafe cycle allocates nothing either: a fault must not make the cycle slower.
  template <class... Parts>
  bool fail(UnsafeReason why, int sensor, const Parts&... parts) {
    report.safe = false;
    report.reason = why;
    report.reason_sensor = sensor;
    report.reason_text.clear();
    (append_part(report.reason_text, parts), ...);
    return false;
  }
  // Literals, C strings and std::strings alike (they convert to a view; numbers take the overload below).
  static void append_part(std::string& out, std::string_view text) { out.append(text); }
  template <class Number>
    requires std::is_arithmetic_v<Number>
  static void append_part(std::string& out, Number x) {
    append_number(out, static_cast<double>(x));
  }

  // The speed limit (zero in an unsafe cycle) and the cycle's total time.
  const CycleReport& finish(double dt) {
    CycleReport& r = report;
    const auto limit = velocity.update(r.min_distance, dt, r.safe);
    r.velocity_scale = limit.scale;
    r.log_scale = limit.log_scale;
    r.ssm_speed_mps = limit.ssm_speed_mps;
    r.stage_ms.velocity = lap();
    r.stage_ms.total = std::chrono::duration<double, std::milli>(Clock::now() - cycle_start).count();
    return r;
  }

  // The steps of the cycle, in order (DESIGN.md); each returns false when the cycle is unsafe.
  void start_report(const CycleInput& in);
  bool check_input(const CycleInput& in);
  void place_robot(const CycleInput& in);
  int generate_zones();
  bool join_zones();
  void run_per_sensor(const CycleInput& in);
  void split_per_sensor_time(double section_ms);
  bool check_integrity();
  bool collect_sensor_stages();
  void explain_known();
  void fuse();
  bool check_collisions();
  bool with_known() const;  // known bodies to render: the robot or static known objects

  const CycleReport& process(const CycleInput& in);

  // The report's explanations of the colliding and the closest fused object.
  void explain_objects(const CycleInput& in) {
    attribution_views.resize(sensors.size());
    for (size_t i = 0; i < sensors.size(); ++i) {
      const SensorStage::Config& sc = stage_config(config, i);
      const ShadowIntervals& iv = stages[i]->intervals();
      attribution_views[i] = {&sensors[i], stages[i]->pool() > 1 ? stages[i]->pooled_depth() : in.frames[i].depth,
                              stages[i]->labels(), outputs[i].hulls.items(), iv.cls,
                              iv.t_near, iv.t_far, stages[i]->near_depth(), sc.noise_margin, sc.noise_margin_per_m,
                              stages[i]->virtual_near_depth()};
    }
    const auto objects = fused.items();
    if (report.collision_object >= 0 && report.collision_object < static_cast<int>(objects.size()))
      attribution.explain(objects[report.collision_object], attribution_views, report.collision_explain);
    if (report.closest_object >= 0 && report.closest_object < static_cast<int>(objects.size()))
      attribution.explain(objects[report.closest_object], attribution_views, report.closest_explain);
  }

  // For the report: per known body, the intersection over sensors of its virtual hulls.
  void report_known_volumes() {
    known.clear();
    known_ids.clear();
    for (const auto& view : known_views)
      for (const ShadowHull& h : view)
        if (std::find(known_ids.begin(), known_ids.end(), h.link) == known_ids.end()) known_ids.push_back(h.link);
    for (const int id : known_ids) {
      known_fusion.fuse(known_views, space.polytope(), known_one, nullptr, id);
      for (const FusedObject& k : known_one) known.push() = k;
    }
  }

  // Sensor i's virtual image of everything known: the robot now, and the static known objects
  // (the nearer surface wins per pixel), at the camera's resolution.
  void render_known(int i) {
    if (!robot_scene) {
      virtual_depth[i] = static_depth[i];  // copy-assignment reuses the capacity
      virtual_links[i] = static_ids[i];
      return;
    }
    robot_scene->render(cameras[i], virtual_depth[i], virtual_links[i], 0, &render_scratch[i]);
    if (static_depth.empty()) return;
    auto& d = virtual_depth[i].pixels;
    auto& id = virtual_links[i].pixels;
    const auto& sd = static_depth[i].pixels;
    const auto& sid = static_ids[i].pixels;
    for (size_t p = 0; p < d.size(); ++p) {
      if (!std::isnan(sd[p]) && !(d[p] <= sd[p])) {
        d[p] = sd[p];
        id[p] = sid[p];
      }
    }
  }
};

const CycleReport& Engine::Impl::process(const CycleInput& in) {
  cycle_start = lap_start = Clock::now();
  start_report(in);
  const double dt = std::isfinite(last_time) ? in.time - last_time : 0.0;
  last_time = in.time;
  CycleReport& r = report;

  if (!check_input(in)) {
    r.stage_ms.zones = lap();
    return finish(dt);
  }
  place_robot(in);
  r.stage_ms.zones = lap();
  // The safety zones depend on the joint state only: they are generated in a task beside the
  // serial steps after the per-sensor section (integrity verdicts, known space, fusion: a core is
  // idle there, while the section keeps both busy) and joined before the distance step, the first
  // that reads them.
  bool ok = true;
  arena.execute([&] {
    run_per_sensor(in);
    split_per_sensor_time(lap());
    tbb::task_group zone_task;
    zone_task.run([&] { zone_failed = generate_zones(); });
    ok = check_integrity() && collect_sensor_stages();
    if (ok) {
      explain_known();
      r.stage_ms.known = lap();
      fuse();
      r.stage_ms.fusion = lap();
    }
    zone_task.wait();
  });
  r.stage_ms.zones += lap();  // the wait for the zone task beyond the steps above
  if (!join_zones() || !ok) return finish(dt);
  r.safety_zones = std::span<const ConvexPolytope>(zones.zones.data(), zones.size());
  arena.execute([&] { r.safe = check_collisions(); });  // its distances on the arena's threads
  r.stage_ms.distance = lap();
  if (r.safe || r.collision) explain_objects(in);
  r.stage_ms.explain = lap();
  return finish(dt);
}

void Engine::Impl::start_report(const CycleInput& in) {
  CycleReport& r = report;
  const int n = static_cast<int>(sensors.size());
  r.frame = frame++;
  r.time = in.time;
  r.safe = false;
  r.reason = UnsafeReason::none;
  r.reason_text.clear();
  r.reason_sensor = -1;
  r.min_distance = 0;
  r.closest_zone = r.closest_object = -1;
  r.collision = false;
  r.collision_config = r.collision_zone = r.collision_object = r.collision_link = -1;
  r.collision_explain.clear();
  r.closest_explain.clear();
  r.segments.assign(n, 0);
  r.hidden_pixels.assign(n, 0);
  r.robot_pixels.assign(n, 0);
  r.speck_pixels.assign(n, 0);
  r.camera_shift.assign(n, std::numeric_limits<double>::quiet_NaN());
  r.fused = r.robot_pieces = r.known = r.zones = 0;
  r.fusion_clips = r.fusion_covers = r.fusion_known_covers = r.fusion_voxel_pruned = r.fusion_body_boxed = r.voxel_misses = 0;
  r.fusion_grouped = 0;
  r.work_spent = 0;
  r.fallbacks = {};
  work.reset();
  r.voxels_marked = 0;
  r.fusion_tried.clear();
  r.fusion_survived.clear();
  r.stage_ms = {};
  r.fused_objects = {};
  r.robot_piece = {};
  r.known_volumes = {};
  r.safety_zones = {};
}

// Anything wrong with the input makes the cycle unsafe, with the reason.
bool Engine::Impl::check_input(const CycleInput& in) {
  const int n = static_cast<int>(sensors.size());
  if (config.robot) {
    const size_t dof = static_cast<size_t>(config.robot->dof());
    if (in.q_now.size() != dof)
      return fail(UnsafeReason::joint_state, -1, "joint state: expected ", dof, " values, got ", in.q_now.size());
    if (const size_t j = first_non_finite(in.q_now); j < dof)
      return fail(UnsafeReason::joint_state, -1, "joint state: joint ", j + 1, " of ", dof, " is ", in.q_now[j]);
    if (in.lookahead.size() % dof != 0)
      return fail(UnsafeReason::joint_state, -1, "lookahead: expected a multiple of ", dof, " values, got ",
                  in.lookahead.size());
    if (const size_t j = first_non_finite(in.lookahead); j < in.lookahead.size())
      return fail(UnsafeReason::joint_state, -1, "lookahead: configuration ", j / dof + 1, ", joint ", j % dof + 1,
                  " is ", in.lookahead[j]);
  }
  if (static_cast<int>(in.frames.size()) != n)
    return fail(UnsafeReason::frame_missing, -1, "expected ", n, " frames, got ", in.frames.size());
  for (int i = 0; i < n; ++i) {
    const SensorFrame& f = in.frames[i];
    const std::string& name = sensors[i].name();
    if (f.depth.empty()) return fail(UnsafeReason::frame_missing, i, "sensor ", name, ": no frame");
    if (static_cast<int>(f.depth.size()) != cameras[i].pixel_count())
      return fail(UnsafeReason::frame_size, i, "sensor ", name, ": frame has ", f.depth.size(), " pixels, expected ",
                  cameras[i].pixel_count());
    if (!std::isfinite(f.timestamp) || std::fabs(f.timestamp - in.time) > config.max_frame_age)
      return fail(UnsafeReason::frame_stale, i, "sensor ", name, ": frame time ", f.timestamp, " s is more than ",
                  config.max_frame_age, " s from the cycle time ", in.time);
  }
  return true;
}

// The robot at q_now: its scene (for the virtual images) and its known bodies; the joint
// configurations of the safety zones (q_now, then every lookahead configuration).
void Engine::Impl::place_robot(const CycleInput& in) {
  if (!config.robot) return;
  const int dof = config.robot->dof();
  const int k = 1 + static_cast<int>(in.lookahead.size()) / dof;
  configurations.resize(k, dof);
  std::copy(in.q_now.begin(), in.q_now.end(), configurations[0].begin());
  for (int c = 1; c < k; ++c)
    std::copy_n(in.lookahead.begin() + static_cast<std::ptrdiff_t>(c - 1) * dof, dof, configurations[c].begin());
  robot_scene->set_configuration(in.q_now);
  if (body_links.empty()) return;
  config.robot->link_poses(in.q_now, config.X_WB, X_WL);
  for (size_t b = 0; b < body_links.size(); ++b) {
    bodies[b] = link_bodies_L[b];  // copy-assignment reuses the capacity
    bodies[b].transform(X_WL[body_links[b]]);
  }
}

// Safety zones at q_now (configuration 0) and over the motion to every lookahead configuration
// (swept: nothing between two samples goes unchecked). Runs in the zone task: touches only the
// zone generator and `zones`. Returns the zone that failed, or -1.
int Engine::Impl::generate_zones() {
  if (!config.robot) return -1;
  if (config.swept_zones) return zone_generator->generate_swept(configurations, config.X_WB, zones);
  zone_generator->generate(configurations, config.X_WB, zones);
  return -1;
}

// After the zone task: a failed zone makes the cycle unsafe (its zone is empty: never free
// space). It outranks the reason of any step after it, as when the zones ran first; the report
// then also holds what those steps measured.
bool Engine::Impl::join_zones() {
  report.zones = zones.size();
  if (zone_failed >= 0) {
    const int z = zone_failed;
    return fail(UnsafeReason::hull_failed, -1, "swept zone ", z, " (link ", zones.sources[z].link,
                ", configuration ", zones.sources[z].config - 1, " to ", zones.sources[z].config, ") failed");
  }
  return true;
}

bool Engine::Impl::with_known() const { return robot_scene || !static_depth.empty(); }

// Per sensor, in one parallel section: its virtual image, camera integrity, then both passes of
// the sensor stage and its voxel marks. One section instead of three: 4 sensors on 2 threads
// balance over all of their work, with one wait instead of three. A sensor whose integrity fails
// still runs its stage (wasted only in that unsafe cycle: check_integrity then stops the cycle
// before any stage output is used; the stage keeps no state between cycles).
void Engine::Impl::run_per_sensor(const CycleInput& in) {
  const int n = static_cast<int>(sensors.size());
  const bool with = with_known();
  // Runs inside process()'s arena.
  tbb::parallel_for(0, n, [&](int i) {
    auto t = Clock::now();
    const auto step = [&t] {
      const auto now = Clock::now();
      const double ms = std::chrono::duration<double, std::milli>(now - t).count();
      t = now;
      return ms;
    };
    if (with) render_known(i);
    sensor_ms[i][0] = step();
    if (config.integrity.enabled)
      integrity[i]->check(in.frames[i].depth, with ? std::span<const float>(virtual_depth[i].pixels) : std::span<const float>(),
                          with ? std::span<const std::int32_t>(virtual_links[i].pixels) : std::span<const std::int32_t>());
    sensor_ms[i][1] = step();
    SensorStage::Input input{in.frames[i].depth, {}, {}};
    if (with) {
      input.virtual_depth = virtual_depth[i].pixels;
      input.virtual_links = virtual_links[i].pixels;
    }
    status[i] = stages[i]->run(input, outputs[i]);
    if (voxels) {  // this cycle's hulls only: the layer keeps nothing from the last cycle
      voxels->clear(i);
      voxels->mark(i, outputs[i].hulls.items());
    }
    sensor_ms[i][2] = step();
  });
}

// stage_ms of the per-sensor section: its wall time in the shares of the three steps' time summed
// over the sensors (so the steps still add up to the cycle).
void Engine::Impl::split_per_sensor_time(double section_ms) {
  double sum[3] = {0, 0, 0};
  for (const auto& ms : sensor_ms)
    for (int k = 0; k < 3; ++k) sum[k] += ms[k];
  const double all = sum[0] + sum[1] + sum[2];
  const double share = all > 0 ? section_ms / all : 0;
  report.stage_ms.virtual_images = sum[0] * share;
  report.stage_ms.integrity = sum[1] * share;
  report.stage_ms.sensors = all > 0 ? sum[2] * share : section_ms;
}

// Every camera still sees what its calibration says (checked per sensor in run_per_sensor). The
// first sensor with a verdict makes the cycle unsafe.
bool Engine::Impl::check_integrity() {
  if (!config.integrity.enabled) return true;
  const int n = static_cast<int>(sensors.size());
  for (int i = 0; i < n; ++i) {
    const CameraIntegrity::Result& c = integrity[i]->result();
    if (integrity[i]->learned()) report.camera_shift[i] = c.shift_gain;
    if (c.verdict == CameraIntegrity::Verdict::ok) continue;
    const std::string& name = sensors[i].name();
    switch (c.verdict) {
      case CameraIntegrity::Verdict::blinded:
        return fail(UnsafeReason::camera_blinded, i, "sensor ", name, ": covered or blinded, ", c.pixels, " of ", c.of,
                    " pixels without a valid reading or at minimum range");
      case CameraIntegrity::Verdict::moved:
        return fail(UnsafeReason::camera_moved, i, "sensor ", name,
                    ": moved since commissioning (the static cell fits a shifted image better: ", c.pixels, " of ",
                    c.of, " pixels); recalibrate and restart");
      default:
        return fail(UnsafeReason::robot_mismatch, i, "sensor ", name, ": sees through the robot at ", c.pixels, " of ",
                    c.of, " pixels of its silhouette: the joint state (or the camera pose) is wrong");
    }
  }
  return true;
}

// A and B per sensor (run in run_per_sensor): the stages' results into the report.
bool Engine::Impl::collect_sensor_stages() {
  CycleReport& r = report;
  const int n = static_cast<int>(sensors.size());
  for (int i = 0; i < n; ++i) {
    r.segments[i] = static_cast<int>(outputs[i].hulls.size());
    r.hidden_pixels[i] = outputs[i].hidden_pixels;
    r.robot_pixels[i] = outputs[i].robot_pixels;
    r.speck_pixels[i] = outputs[i].speck_pixels;
    if (status[i] == SensorStage::Status::frame_size)
      return fail(UnsafeReason::frame_size, i, "sensor ", sensors[i].name(), ": image size mismatch");
    if (status[i] == SensorStage::Status::hull_failed)
      return fail(UnsafeReason::hull_failed, i, "sensor ", sensors[i].name(), ": a shadow hull failed");
    hull_views[i] = outputs[i].hulls.items();
    known_views[i] = outputs[i].known_hulls.items();
  }
  return true;
}

// B: the space the known bodies explain.
void Engine::Impl::explain_known() {
  known_space.set(with_known() ? std::span<const std::span<const ShadowHull>>(known_views)
                               : std::span<const std::span<const ShadowHull>>(),
                  bodies);
  if (with_known() && config.report_known_volumes) report_known_volumes();
  report.known = static_cast<int>(known.size());
  report.known_volumes = known.items();
}

// A4: fusion of the real hulls (explained known-body tuples dropped on the way), the fragment
// groups, and the voxel layer's second opinion.
void Engine::Impl::fuse() {
  CycleReport& r = report;
  KnownSpace* explained = with_known() ? &known_space : nullptr;
  if (voxels) voxels->combine();
  fusion.fuse(hull_views, space.polytope(), fused, explained, Fusion::kAllLinks, voxels.get(), &work);
  const Fusion::Stats& fs = fusion.stats();
  r.fusion_clips = fs.clips;
  r.fusion_covers = fs.covers;
  r.fusion_known_covers = fs.known_covers;
  r.fusion_tried.assign(fs.tried.begin(), fs.tried.end());
  r.fusion_survived.assign(fs.survived.begin(), fs.survived.end());
  r.fusion_voxel_pruned = fs.voxel_pruned;
  r.fusion_body_boxed = fs.body_boxed;
  r.fusion_grouped = groups.merge(hull_views, space.polytope(), fused, explained, &work);
  if (voxels) {  // the second opinion: every vertex of an exact fused object lies in marked voxels
    r.voxels_marked = voxels->marked_count();
    for (const FusedObject& o : fused) {
      if (o.cover || o.group) continue;  // these may reach beyond (they skip sensors)
      bool inside = true;
      for (const Vec3& v : o.polytope.vertices()) inside = inside && voxels->marked(v);
      r.voxel_misses += !inside;
    }
  }
  r.fused = static_cast<int>(fused.size());
  r.fused_objects = fused.items();
}

// C: distance and collision.
bool Engine::Impl::check_collisions() {
  CycleReport& r = report;
  const auto zone_polytopes = std::span<const ConvexPolytope>(zones.zones.data(), zones.size());
  const auto& c = collision.check(zone_polytopes, zones.sources, fused.items(), known_space, &work);
  r.work_spent = work.spent();
  r.fallbacks = work.fallbacks();
  r.min_distance = c.min_distance;
  r.closest_zone = c.closest_zone;
  r.closest_object = c.closest_object;
  r.closest_point_zone = c.closest_point_zone;
  r.closest_point_object = c.closest_point_object;
  r.robot_pieces = c.skipped_known + fusion.stats().pruned + fusion.stats().explained;
  r.robot_piece = collision.inside_known();
  if (!c.ok) {
    return fail(UnsafeReason::distance_failed, -1, "distance computation failed for zone ", c.failed_zone,
                " and object ", c.failed_object);
  }
  if (c.collision) {
    r.collision = true;
    r.collision_config = c.collision_config;
    r.collision_zone = c.collision_zone;
    r.collision_object = c.collision_object;
    r.collision_link = zones.sources[c.collision_zone].link;
    return fail(UnsafeReason::collision, -1, "collision at configuration ", c.collision_config, ": zone ",
                c.collision_zone, " (link ", zones.sources[c.collision_zone].link, ") meets object ",
                c.collision_object);
  }
  return true;
}

Engine::Engine(EngineConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
Engine::~Engine() = default;
const CycleReport& Engine::process(const CycleInput& input) { return impl_->process(input); }
const EngineConfig& Engine::config() const { return impl_->config; }
std::span<const Sensor> Engine::sensors() const { return impl_->sensors; }
int Engine::pool(int sensor) const { return impl_->stages[sensor]->pool(); }
std::span<const float> Engine::pooled_depth(int sensor) const { return impl_->stages[sensor]->pooled_depth(); }
const ConvexPolytope& Engine::surveilled_space() const { return impl_->space.polytope(); }
const Aabb& Engine::surveilled_bounds() const { return impl_->space.bounds(); }
std::span<const std::int32_t> Engine::labels(int sensor) const { return impl_->stages[sensor]->labels(); }
std::span<const ShadowHull> Engine::hulls(int sensor) const { return impl_->outputs[sensor].hulls.items(); }
std::span<const ShadowHull> Engine::known_hulls(int sensor) const {
  return impl_->outputs[sensor].known_hulls.items();
}
std::span<const float> Engine::near_depth(int sensor) const { return impl_->stages[sensor]->near_depth(); }
bool Engine::explained(const Vec3& p_W) const { return impl_->known_space.explains(p_W); }

}  // namespace cellwatch
