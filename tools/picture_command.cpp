// cellwatch picture SCENARIO --frame N --out FILE.png: one cycle seen from above. The surveilled
// space, the sensors, the true objects (simulation ground truth), the fused objects coloured by
// what they hold, the known volumes and the safety zones, projected onto the floor.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/ground_truth.h"
#include "engine/occupancy_map.h"
#include "engine/scenario.h"
#include "kernels/convex_hull_2d.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"
#include "sensors/image_io.h"

namespace cellwatch::tools {

namespace {

struct PictureArgs {
  std::string scenario, out;
  int frame = 0;
  int size = 900;
  bool no_noise = false;
  std::string octomap;
  double resolution = 0.05;
};

using Rgb = std::array<double, 3>;

// A top-view canvas over the world's x-y plane.
class Canvas {
 public:
  Canvas(const Aabb& area, int size) : area_(area) {
    const Vec3 s = area.size();
    scale_ = size / std::max(s.x, s.y);
    w_ = static_cast<int>(s.x * scale_) + 1;
    h_ = static_cast<int>(s.y * scale_) + 1;
    rgb_.assign(static_cast<size_t>(w_) * h_ * 3, 255);
  }
  // Pixel coordinates of a world point (y up in the picture).
  std::pair<double, double> px(const Vec3& p) const {
    return {(p.x - area_.min.x) * scale_, (area_.max.y - p.y) * scale_};
  }
  // Fills the convex hull of the points' projections, blended with `alpha`.
  void fill(std::span<const Vec3> points, const Rgb& c, double alpha) {
    const auto poly = hull(points);
    if (poly.size() < 3) return;
    double y0 = 1e30, y1 = -1e30;
    for (const auto& [x, y] : poly) y0 = std::min(y0, y), y1 = std::max(y1, y);
    for (int y = std::max(0, static_cast<int>(y0)); y <= std::min(h_ - 1, static_cast<int>(y1)); ++y) {
      const double yc = y + 0.5;
      double xl = 1e30, xr = -1e30;
      for (size_t i = 0; i < poly.size(); ++i) {
        const auto [ax, ay] = poly[i];
        const auto [bx, by] = poly[(i + 1) % poly.size()];
        if ((ay <= yc) == (by <= yc)) continue;
        const double x = ax + (yc - ay) / (by - ay) * (bx - ax);
        xl = std::min(xl, x), xr = std::max(xr, x);
      }
      for (int x = std::max(0, static_cast<int>(xl)); x <= std::min(w_ - 1, static_cast<int>(xr)); ++x) blend(x, y, c, alpha);
    }
  }
  // The outline of the convex hull of the points' projections.
  void outline(std::span<const Vec3> points, const Rgb& c) {
    const auto poly = hull(points);
    for (size_t i = 0; i < poly.size(); ++i) line(poly[i], poly[(i + 1) % poly.size()], c);
  }
  void dot(const Vec3& p, const Rgb& c, int radius) {
    const auto [x, y] = px(p);
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx)
        if (dx * dx + dy * dy <= radius * radius) blend(static_cast<int>(x) + dx, static_cast<int>(y) + dy, c, 1);
  }
  void save(const std::string& path) const { write_rgb_png(path, w_, h_, rgb_); }

 private:
  using P2 = std::pair<double, double>;
  std::vector<P2> hull(std::span<const Vec3> points) const {
    std::vector<Point2> p;
    for (const Vec3& v : points) {
      const auto [x, y] = px(v);
      p.push_back({x, y});
    }
    std::vector<int> h;
    convex_hull_2d(p, h);
    std::vector<P2> poly;
    for (const int i : h) poly.push_back({p[i].x, p[i].y});
    return poly;
  }
  void line(P2 a, P2 b, const Rgb& c) {
    const int steps = static_cast<int>(std::max(std::fabs(b.first - a.first), std::fabs(b.second - a.second))) + 1;
    for (int s = 0; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      blend(static_cast<int>(a.first + t * (b.first - a.first)), static_cast<int>(a.second + t * (b.second - a.second)), c, 1);
    }
  }
  void blend(int x, int y, const Rgb& c, double alpha) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
    uint8_t* p = &rgb_[(static_cast<size_t>(y) * w_ + x) * 3];
    for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(std::lround((1 - alpha) * p[k] + alpha * c[k]));
  }

  Aabb area_;
  double scale_ = 1;
  int w_ = 0, h_ = 0;
  std::vector<uint8_t> rgb_;
};

void picture(const PictureArgs& a) {
  Scenario sc = load_scenario(a.scenario);
  sc.engine.report_known_volumes = true;
  std::unique_ptr<Engine> engine;
  try {
    engine = std::make_unique<Engine>(sc.engine);
  } catch (const ConfigError& e) {
    throw ConfigError(a.scenario + ": " + e.what());
  }
  if (a.frame < 0 || a.frame >= sc.cell.run.frames)
    throw ConfigError("--frame " + std::to_string(a.frame) + ": " + a.scenario + " has frames 0.." +
                      std::to_string(sc.cell.run.frames - 1));
  CellSimulation sim(sc.cell);
  std::optional<SimulatedRobot> robot;
  if (sc.robot) robot.emplace(sim, *sc.robot);
  const double t = sc.cell.run.frame_time(a.frame);
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  sim.render_frame(a.frame, depth, ids, !a.no_noise);
  std::vector<SensorFrame> frames;
  for (const DepthImage& d : depth) frames.push_back({d.pixels, t});
  CycleInput in{t, frames, {}, {}};
  JointConfigurations lookahead;
  if (sc.robot) {
    in.q_now = robot->q();
    sc.robot->trajectory.lookahead(t, sc.robot->lookahead, lookahead);
    in.lookahead = {lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof())};
  }
  const CycleReport& r = engine->process(in);
  GroundTruth truth(sc.cell, sc.robot ? &*sc.robot : nullptr, sc.engine.known_objects, engine->surveilled_space());
  truth.set_time(t, in.q_now);
  std::vector<GroundTruth::Kind> kinds;
  truth.classify(r.fused_objects, kinds);

  Aabb area = sc.cell.clip_box;
  for (const Sensor& s : sc.cell.sensors) area.extend(s.origin_W());
  area = area.inflated(0.3);
  Canvas canvas(area, a.size);
  const Rgb grey{205, 205, 205}, green{40, 150, 60}, red{220, 40, 40}, violet{150, 60, 200}, orange{240, 150, 30},
      blue{40, 80, 220}, black{0, 0, 0};
  canvas.fill(engine->surveilled_space().vertices(), {235, 240, 250}, 1);
  canvas.outline(ConvexPolytope::box(sc.cell.clip_box).vertices(), grey);
  canvas.outline(engine->surveilled_space().vertices(), {120, 140, 200});
  for (const FusedObject& k : r.known_volumes) canvas.fill(k.polytope.vertices(), orange, 0.15);
  for (const SceneObject& o : sc.cell.objects) {
    std::vector<Vec3> corners;
    for (const PlacedShape& s : o.primitives(t)) {
      const Aabb b = s.shape.bounds();
      for (int c = 0; c < 8; ++c)
        corners.push_back(s.X_WP * Vec3{(c & 1) ? b.max.x : b.min.x, (c & 2) ? b.max.y : b.min.y, (c & 4) ? b.max.z : b.min.z});
      canvas.outline(corners, green);
      corners.clear();
    }
  }
  for (size_t j = 0; j < r.fused_objects.size(); ++j) {
    if (j < r.robot_piece.size() && r.robot_piece[j]) continue;
    const bool pseudo = kinds[j] == GroundTruth::Kind::pseudo;
    canvas.fill(r.fused_objects[j].polytope.vertices(), pseudo ? violet : red, 0.45);
  }
  // Zones are configuration-major: the first ones are q_now's.
  const size_t zones_now = r.safety_zones.size() / (1 + (sc.robot ? sc.robot->lookahead.count : 0));
  for (size_t z = 0; z < r.safety_zones.size(); ++z)
    canvas.outline(r.safety_zones[z].vertices(), z < zones_now ? blue : Rgb{150, 170, 235});
  for (const Sensor& s : sc.cell.sensors) canvas.dot(s.origin_W(), black, 5);
  if (r.collision) canvas.dot(r.closest_point_zone, red, 7);
  canvas.save(a.out);
  std::printf("%s frame %d (t = %.2f s): %s; %d fused objects (%d pseudo), min distance %s -> %s\n", a.scenario.c_str(),
              a.frame, t, r.safe ? "safe" : r.reason_text.c_str(), r.fused,
              static_cast<int>(std::count(kinds.begin(), kinds.end(), GroundTruth::Kind::pseudo)),
              std::isfinite(r.min_distance) ? (std::to_string(r.min_distance).substr(0, 5) + " m").c_str() : "none",
              a.out.c_str());
  std::printf("  top view: pale blue S (clip box grey), green true objects, red fused obstacles, violet "
              "pseudo-objects, orange known volumes, blue safety zones (darker: now), black sensors\n");
  if (!a.octomap.empty()) {
    const OccupancyMapStats m =
        write_occupancy_map(sc.cell.sensors, depth, engine->surveilled_bounds(), a.resolution, a.octomap);
    std::printf("  occupancy map (diagnostic): %ld occupied, %ld free leaves at %.3g m -> %s\n", m.occupied_leaves,
                m.free_leaves, a.resolution, a.octomap.c_str());
  }
}

}  // namespace

void add_picture_command(CLI::App& app) {
  auto args = std::make_shared<PictureArgs>();
  auto* cmd = app.add_subcommand(
      "picture",
      "Run one cycle of a scenario and draw it from above as a PNG: the surveilled space, sensors, true objects, "
      "fused objects (obstacles red, pseudo-objects violet, by the simulation's ground truth), known volumes and "
      "safety zones.");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--frame", args->frame, "Frame number (time = frame / run.rate_hz)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", args->out, "Output PNG file")->required();
  cmd->add_option("--size", args->size, "Picture size in pixels (the longer side)")
      ->capture_default_str()
      ->check(CLI::Range(16, 16384));
  cmd->add_flag("--no-noise", args->no_noise, "Noise-free sensors");
  cmd->add_option("--octomap", args->octomap,
                  "Also write the frame's rays as an OctoMap occupancy tree (.bt) over S's bounds (diagnostic)");
  cmd->add_option("--resolution", args->resolution, "Octomap voxel size, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->callback([args] { picture(*args); });
}

}  // namespace cellwatch::tools
