#include "tools/cell_check.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>

#include "kernels/intersect.h"
#include "robot/safety_zones.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "sensors/number_text.h"
#include "tools/reading_causes.h"
#include "tools/stop_cause.h"
#include "tools/text_format.h"

namespace cellwatch::tools {

namespace {

// The ray o + t d (unit d) inside the box: [t_in, t_out]; t_in > t_out when it misses.
std::array<double, 2> ray_box(const Vec3& o, const Vec3& d, const Aabb& b) {
  double t0 = 0, t1 = INFINITY;
  const double oa[] = {o.x, o.y, o.z}, da[] = {d.x, d.y, d.z};
  const double lo[] = {b.min.x, b.min.y, b.min.z}, hi[] = {b.max.x, b.max.y, b.max.z};
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(da[a]) < 1e-300) {
      if (oa[a] < lo[a] || oa[a] > hi[a]) return {1, 0};
      continue;
    }
    double ta = (lo[a] - oa[a]) / da[a], tb = (hi[a] - oa[a]) / da[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return {t0, t1};
}

Vec3 ray_dir(const Sensor& s, size_t p) {
  const RayGrid& g = s.center_rays();
  return {g.x_W[p], g.y_W[p], g.z_W[p]};
}

// The clip-box face a point on its boundary lies on: key and name.
struct Face {
  const char* key;
  const char* name;
  int axis;
  bool max;
};
const Face kFaces[] = {{"cell.clip_box.min[0]", "west wall (min x)", 0, false}, {"cell.clip_box.max[0]", "east wall (max x)", 0, true},
                       {"cell.clip_box.min[1]", "south wall (min y)", 1, false}, {"cell.clip_box.max[1]", "north wall (max y)", 1, true},
                       {"cell.clip_box.min[2]", "floor (min z)", 2, false},    {"cell.clip_box.max[2]", "ceiling (max z)", 2, true}};

int face_of(const Vec3& p, const Aabb& b) {
  const double d[] = {p.x - b.min.x, b.max.x - p.x, p.y - b.min.y, b.max.y - p.y, p.z - b.min.z, b.max.z - p.z};
  return static_cast<int>(std::min_element(d, d + 6) - d);
}

double axis_value(const Vec3& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

const SensorStage::Config& stage_config(const EngineConfig& c, size_t i) {
  return c.sensor_stages.size() == 1 ? c.sensor_stages[0] : c.sensor_stages[i];
}

}  // namespace

CellCheck::CellCheck(const Scenario& sc, Engine& engine, const Options& options)
    : sc_(sc), engine_(engine), options_(options) {
  CellSimulation sim(sc.cell);
  std::optional<SimulatedRobot> robot;
  if (sc.robot) robot.emplace(sim, *sc.robot);
  check_zones();  // also sets working_
  check_readings(sim);
  check_noise_band(sim);
  check_space();
  check_pixels();
  if (options_.timed_cycles > 0) check_cycle_time(sim, robot ? &*robot : nullptr);
}

void CellCheck::check_zones() {
  working_ = Aabb{};
  if (!sc_.robot) return;
  const RobotConfig& r = *sc_.robot;
  SafetyZoneGenerator zones_of(*r.model, SafetyZoneOptions{.margin = r.safety_margin, .static_links = sc_.engine.static_link_zones});
  JointConfigurations q;
  constexpr int kSamples = 40;
  q.resize(kSamples, r.model->dof());
  const double t0 = r.trajectory.start_time(), t1 = r.trajectory.end_time();
  for (int k = 0; k < kSamples; ++k) r.trajectory.sample(t0 + (t1 - t0) * k / (kSamples - 1), q[k]);
  SafetyZones zones;
  zones_of.generate(q, r.X_WB, zones);
  const ConvexPolytope& space = engine_.surveilled_space();
  std::vector<double> out_by_link(static_cast<size_t>(r.model->link_count()), 0.0);
  std::vector<double> time_by_link(out_by_link.size(), 0.0);
  bool first = true;
  for (int z = 0; z < zones.size(); ++z) {
    const ConvexPolytope& zone = zones.zones[static_cast<size_t>(z)];
    if (first) working_ = zone.bounds();
    else working_.extend(zone.bounds());
    first = false;
    const size_t link = static_cast<size_t>(zones.sources[static_cast<size_t>(z)].link);
    for (const Vec3& v : zone.vertices()) {
      const double out = space.max_plane_distance(v);
      if (out > out_by_link[link]) {
        out_by_link[link] = out;
        time_by_link[link] = t0 + (t1 - t0) * zones.sources[static_cast<size_t>(z)].config / (kSamples - 1);
      }
    }
  }
  std::string links;
  double worst = 0, worst_t = 0;
  for (size_t l = 0; l < out_by_link.size(); ++l)
    if (out_by_link[l] > 1e-3) {
      links += (links.empty() ? "" : ", ") + r.model->link(static_cast<int>(l)).name + " (" + metres_text(out_by_link[l]) + ")";
      if (out_by_link[l] > worst) worst = out_by_link[l], worst_t = time_by_link[l];
    }
  if (links.empty()) return;
  warnings_.push_back(
      {"zones_outside", -1,
       "the safety zones of " + links + " reach outside S (the clip box seen by every sensor), the farthest " +
           metres_text(worst) + " at t = " + number_text(worst_t, 3) + " s: an obstacle there is never seen" +
           (worst < r.safety_margin ? " (the links themselves stay inside S: less than robot.safety_margin)" : ""),
       "grow cell.clip_box or move or add sensors so that every sensor sees the robot's working region"});
}

void CellCheck::check_readings(CellSimulation& sim) {
  const auto& sensors = sc_.cell.sensors;
  ReadingCauses causes(sensors);
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  const int frames = std::max(1, std::min(options_.sample_frames, sc_.cell.run.frames));
  const Aabb& box = sc_.cell.clip_box;
  for (size_t i = 0; i < sensors.size(); ++i) {
    const Sensor& s = sensors[i];
    long counts[ReadingCauses::cause_count] = {}, crossing[ReadingCauses::cause_count] = {};
    SegmentExplanation where[ReadingCauses::cause_count];  // pixel box and border per cause
    for (auto& w : where) w.u_min = s.width(), w.v_min = s.height(), w.u_max = w.v_max = -1;
    for (int f = 0; f < frames; ++f) {
      const int k = f * sc_.cell.run.frames / frames;
      sim.render_frame(k, depth, ids, false);
      causes.render(sim.world().scene());
      for (size_t p = 0; p < static_cast<size_t>(s.pixel_count()); ++p) {
        const auto c = causes.cause(static_cast<int>(i), p, depth[i].pixels[p]);
        if (c == ReadingCauses::reading) continue;
        ++counts[c];
        SegmentExplanation& w = where[c];
        const int u = static_cast<int>(p % s.width()), v = static_cast<int>(p / s.width());
        w.u_min = std::min(w.u_min, u), w.u_max = std::max(w.u_max, u);
        w.v_min = std::min(w.v_min, v), w.v_max = std::max(w.v_max, v);
        w.at_border = w.at_border || u == 0 || v == 0 || u == s.width() - 1 || v == s.height() - 1;
        if (working_.empty()) continue;
        // Its whole ray inside the box is occupied: does that part cross the working region?
        const Vec3 d = ray_dir(s, p);
        const auto in_box = ray_box(s.origin_W(), d, box), in_work = ray_box(s.origin_W(), d, working_);
        if (std::max(in_box[0], in_work[0]) <= std::min(in_box[1], in_work[1])) ++crossing[c];
      }
    }
    long total = 0, total_crossing = 0;
    for (int c = 1; c < ReadingCauses::cause_count; ++c) total += counts[c], total_crossing += crossing[c];
    const double pixels = static_cast<double>(s.pixel_count()) * frames;
    if (total < options_.min_pixels || total < options_.min_share * pixels) continue;
    std::string text = s.name() + ": " + percent_text(static_cast<double>(total), pixels) +
                       " of its pixels have no reading at the robot's typical configurations (" + std::to_string(frames) +
                       " frames, noise-free):";
    std::string fix;
    const std::string key = "sensors[" + std::to_string(i) + "]";
    const char* names[] = {"", "beyond the range", "nearer than the minimum range", "no surface (open sky)", "dropout"};
    bool first = true;
    for (int c = 1; c < ReadingCauses::cause_count; ++c) {
      if (counts[c] == 0) continue;
      text += std::string(first ? " " : "; ") + count_text(counts[c] / frames) + " per frame " + names[c] +
              (c == ReadingCauses::beyond_range ? " (" + metres_text(s.max_range()) + ")"
               : c == ReadingCauses::nearer_than_min ? " (" + metres_text(s.min_range()) + ")" : std::string()) +
              ", in " + image_region(where[c], s);
      first = false;
      const std::string f = c == ReadingCauses::beyond_range
                                ? "raise " + key + ".range[1] (now " + metres_text(s.max_range()) +
                                      "), aim the sensor so that its corners see the floor or a wall within range, or put a "
                                      "backdrop within range and list it in engine.known_objects"
                            : c == ReadingCauses::nearer_than_min
                                ? "move " + s.name() + " away from the near surface or lower " + key + ".range[0] (now " +
                                      metres_text(s.min_range()) + ") if the camera measures that close"
                                : "give those rays a surface: a backdrop or ceiling object within range (engine.known_objects)";
      fix += (fix.empty() ? "" : "; ") + f;
    }
    if (!working_.empty())
      text += total_crossing > 0 ? ". " + count_text(total_crossing / frames) +
                                       " of these rays per frame cross the robot's working region: their whole rays are "
                                       "occupied, so the robot stops wherever the other sensors cannot cut them off"
                                 : ". None of their rays crosses the robot's working region";
    warnings_.push_back({"no_reading", static_cast<int>(i), text, fix});
  }
}

void CellCheck::check_noise_band(CellSimulation& sim) {
  const auto& sensors = sc_.cell.sensors;
  ReadingCauses causes(sensors);
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  sim.render_frame(0, depth, ids, false);
  causes.render(sim.world().scene());
  const Aabb& box = sc_.cell.clip_box;
  std::vector<unsigned char> known(sc_.cell.objects.size(), 0);  // per object id
  for (size_t o = 0; o < known.size(); ++o)
    for (const KnownObject& k : sc_.engine.known_objects) known[o] = known[o] || k.name == sc_.cell.objects[o].name();
  for (size_t i = 0; i < sensors.size(); ++i) {
    const Sensor& s = sensors[i];
    const SensorStage::Config& st = stage_config(sc_.engine, i);
    const double filter = st.mean_filter ? 0.5 : 1.0;
    const double sigma = filter * sc_.cell.noise[i].sigma, sigma_per_m = filter * sc_.cell.noise[i].sigma_per_m;
    if (sigma == 0 && sigma_per_m == 0) continue;
    int count[6] = {};
    double shift[6] = {}, band_at[6] = {}, range_at[6] = {};
    for (size_t p = 0; p < static_cast<size_t>(s.pixel_count()); ++p) {
      const float d = causes.depth(static_cast<int>(i), p);
      if (!(d > 0 && std::isfinite(d)) || !s.in_range(d)) continue;
      // The robot (ids after the objects) and known objects are suppressed: their readings never
      // become specks.
      const int id = causes.id(static_cast<int>(i), p);
      if (id >= static_cast<int>(known.size()) || (id >= 0 && known[static_cast<size_t>(id)])) continue;
      const double r = d * s.center_rays().range_factor[p];
      const Vec3 dir = ray_dir(s, p);
      const auto t = ray_box(s.origin_W(), dir, box);
      if (!(t[0] <= t[1])) continue;
      // The reading scatters over r +- 3 sigma and is pulled by the margin: the ray's occupied
      // interval flickers between "a surface in the box" and "saw through" when the box's far
      // side lies in that band.
      const double margin = st.noise_margin + st.noise_margin_per_m * r, spread = 3 * (sigma + sigma_per_m * r);
      const double lo = r - margin - spread, hi = r - margin + spread;
      if (!(t[1] > lo && t[1] < hi && t[0] < lo)) continue;
      const int f = face_of(s.origin_W() + dir * t[1], box);
      ++count[f];
      // The face must move towards the sensor until the exit lies before lo.
      const double along = std::fabs(axis_value(dir, kFaces[f].axis)) * (t[1] - lo);
      if (along > shift[f]) shift[f] = along, band_at[f] = 2 * spread, range_at[f] = r;
    }
    for (int f = 0; f < 6; ++f) {
      if (count[f] < options_.min_pixels) continue;
      const Face& face = kFaces[f];
      const double now = face.max ? axis_value(box.max, face.axis) : axis_value(box.min, face.axis);
      const double target = face.max ? now - shift[f] - 0.01 : now + shift[f] + 0.01;
      warnings_.push_back(
          {"noise_band", static_cast<int>(i),
           s.name() + ": " + count_text(count[f]) + " pixels measure a surface within its noise band (" +
               metres_text(band_at[f]) + " wide at " + metres_text(range_at[f]) + ") of the clip box's " + face.name +
               ": noise puts some of these readings inside the box every cycle, a field of specks",
           "move " + std::string(face.key) + " from " + metres_text(now) + " to " + metres_text(target) +
               " (or beyond the surface by as much), so that the surface's readings stay outside the box"});
    }
  }
}

void CellCheck::check_space() {
  const Aabb& box = sc_.cell.clip_box;
  const double box_volume = box.volume(), space_volume = engine_.surveilled_space().volume();
  if (!(space_volume < options_.space_share * box_volume)) return;
  const ConvexPolytope clip = ConvexPolytope::box(box);
  std::string per_sensor;
  double smallest = INFINITY;
  std::string cutter;
  for (const Sensor& s : sc_.cell.sensors) {
    ConvexPolytope seen;
    const double v = intersect(clip, s.sampled_frustum(), seen) ? seen.volume() : 0.0;
    per_sensor += (per_sensor.empty() ? "" : ", ") + s.name() + " " + percent_text(v, box_volume);
    if (v < smallest) smallest = v, cutter = s.name();
  }
  warnings_.push_back(
      {"small_space", -1,
       "S (the clip box seen by every sensor) is " + percent_text(space_volume, box_volume) +
           " of the clip box; each sensor sees " + per_sensor + " of it, " + cutter + " the least",
       "shrink cell.clip_box to the space the sensors see, or aim or widen " + cutter +
           " (sensors[].pose, fov_deg) so that it sees more of the box"});
}

void CellCheck::check_pixels() {
  const auto& sensors = sc_.cell.sensors;
  for (size_t i = 0; i < sensors.size(); ++i) {
    const Intrinsics& k = sensors[i].intrinsics();
    const double ratio = std::max(k.fx, k.fy) / std::min(k.fx, k.fy);
    if (ratio < 1.01) continue;
    warnings_.push_back({"pixels", static_cast<int>(i),
                         sensors[i].name() + ": non-square pixels (fx " + number_text(k.fx, 5) + ", fy " +
                             number_text(k.fy, 5) + "): footprints are " + number_text(ratio, 3) +
                             " times longer one way, so the detection capability follows the coarser direction",
                         "check sensors[" + std::to_string(i) + "].fov_deg (a single number gives square pixels) or intrinsics"});
  }
  // Simulated dropouts: inside the image a lone one is a speck and removed; at the border it is
  // kept (what lies beyond is unseen) and occupies its whole ray.
  for (size_t i = 0; i < sensors.size(); ++i) {
    const double p = sc_.cell.noise[i].dropout;
    if (!(p > 0)) continue;
    const int w = sensors[i].width(), h = sensors[i].height();
    const double border = 2.0 * (w + h) - 4;
    notes_.push_back(sensors[i].name() + ": sensors[" + std::to_string(i) + "].noise.dropout " + number_text(p, 3) +
                     " gives about " + number_text(p * w * h, 3) + " dropouts per frame, " + number_text(p * border, 2) +
                     " of them on the image border, where each is kept and occupies its whole ray (a sliver along the "
                     "edge of S)");
  }
  // The safety margin each sensor needs (the engine checks it at load; here the numbers).
  if (!sc_.robot || working_.empty()) return;
  for (size_t i = 0; i < sensors.size(); ++i) {
    const SensorStage::Config& st = stage_config(sc_.engine, i);
    double far = 0;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner{(c & 1) ? working_.max.x : working_.min.x, (c & 2) ? working_.max.y : working_.min.y,
                        (c & 4) ? working_.max.z : working_.min.z};
      far = std::max(far, norm(corner - sensors[i].origin_W()));
    }
    notes_.push_back(sensors[i].name() + " needs robot.safety_margin above its known margin, " +
                     metres_text(st.known_margin + st.known_margin_per_m * far) + " at " + metres_text(far) +
                     " (the far corner of the working region); robot.safety_margin is " +
                     metres_text(sc_.robot->safety_margin));
  }
}

void CellCheck::check_cycle_time(CellSimulation& sim, const SimulatedRobot* robot) {
  const auto& sensors = sc_.cell.sensors;
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  std::vector<SensorFrame> frames(sensors.size());
  JointConfigurations lookahead;
  std::vector<double> ms;
  const int warm = 2;
  for (int k = 0; k < warm + options_.timed_cycles; ++k) {
    const double t = sc_.cell.run.frame_time(k);
    sim.render_frame(k, depth, ids, true);
    for (size_t i = 0; i < sensors.size(); ++i) frames[i] = {depth[i].pixels, t};
    CycleInput in{t, frames, {}, {}};
    if (robot && sc_.robot) {
      in.q_now = robot->q();
      sc_.robot->trajectory.lookahead(t, sc_.robot->lookahead, lookahead);
      if (lookahead.count() > 0)
        in.lookahead = std::span<const double>(lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof()));
    }
    const auto t0 = std::chrono::steady_clock::now();
    engine_.process(in);
    if (k >= warm) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2], period = 1000.0 / sc_.cell.run.rate_hz;
  const std::string text = "cycle time: median " + number_text(median, 3) + " ms over " + std::to_string(ms.size()) +
                           " timed cycles against " + number_text(period, 3) + " ms per frame at run.rate_hz " +
                           number_text(sc_.cell.run.rate_hz, 4) + " Hz";
  if (median <= period) {
    notes_.push_back(text);
    return;
  }
  warnings_.push_back({"cycle_time", -1, text + ": the engine cannot keep up",
                       "lower run.rate_hz to " + number_text(std::floor(1000.0 / median * 10) / 10, 3) +
                           " Hz or less, lower the sensors' resolution, or give the engine more cores (engine.threads)"});
}

void CellCheck::print_warnings(std::FILE* out) const {
  for (const CellWarning& w : warnings_)
    std::fprintf(out, "warning [%s] %s\n  fix: %s\n", w.check.c_str(), w.text.c_str(), w.fix.c_str());
  for (const std::string& n : notes_) std::fprintf(out, "note %s\n", n.c_str());
}

}  // namespace cellwatch::tools
