// cellwatch explain SCENARIO --frame N [--out DIR]: why cycle N is safe or not, in words. The
// colliding (or, in a safe cycle, the closest) fused object by its members — each sensor's segment,
// its kind, pixels and place in the image (the engine's attribution, tools/stop_cause.h) — and its
// ground truth; the stop's cause and fix; the commissioning warnings of `cellwatch check` about the
// sensors named. With --out, per sensor its depth image with the object's segments highlighted and
// the cell's top and side views (tools/cell_picture.h) with the object marked.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sensors/config_error.h"
#include "tools/cell_check.h"
#include "tools/cell_picture.h"
#include "tools/command_line.h"
#include "tools/raster.h"
#include "tools/simulated_cycle.h"
#include "tools/stop_cause.h"
#include "tools/text_format.h"

namespace cellwatch::tools {

namespace {

struct ExplainArgs {
  std::string scenario, out;
  int frame = 0;
  int zoom = 0;  // 0: enough to make the image about 640 pixels wide
  bool no_noise = false;
};

// The highlight of the explained object's segments in the sensors' images (pure colours, so that
// a picture can be read back: tests count them).
const Rgb kCollisionSegment{255, 0, 0}, kClosestSegment{255, 140, 0}, kOtherSegment{70, 110, 255},
    kNoReading{255, 235, 160};

// A sensor's depth image (near light, far dark; no reading pale yellow), each pixel `zoom` x
// `zoom`, other segments tinted blue and the explained ones in `colour`.
Raster sensor_picture(const Sensor& s, const DepthImage& depth, std::span<const std::int32_t> labels,
                      std::span<const int> segments, const Rgb& colour, int zoom) {
  Raster img(s.width() * zoom, s.height() * zoom);
  const double d0 = s.min_range(), d1 = s.max_range();
  for (int v = 0; v < s.height(); ++v)
    for (int u = 0; u < s.width(); ++u) {
      const size_t p = static_cast<size_t>(v) * s.width() + u;
      const float d = depth.pixels[p];
      Rgb c = kNoReading;
      if (d > 0 && std::isfinite(d) && s.in_range(d)) {
        const double g = 230 - 170 * std::clamp((d - d0) / std::max(d1 - d0, 1e-9), 0.0, 1.0);
        c = {g, g, g};
      }
      const std::int32_t label = p < labels.size() ? labels[p] : 0;
      if (label > 0 && std::find(segments.begin(), segments.end(), label - 1) != segments.end()) {
        c = colour;
      } else if (label > 0) {
        for (int k = 0; k < 3; ++k) c[k] = 0.6 * c[k] + 0.4 * kOtherSegment[k];
      }
      img.rect(u * zoom, v * zoom, (u + 1) * zoom - 1, (v + 1) * zoom - 1, c);
    }
  return img;
}

void explain(const ExplainArgs& a) {
  SimulatedCycle c(a.scenario, a.frame, !a.no_noise);
  const CycleReport& r = c.report();
  const std::span<const Sensor> sensors = c.engine().sensors();
  std::printf("%s frame %d (t = %.2f s)\n", a.scenario.c_str(), a.frame, c.time());

  // The object explained: the colliding one, else the closest.
  const bool collision = r.collision;
  const std::vector<SegmentExplanation>& members = collision ? r.collision_explain : r.closest_explain;
  const int object = collision ? r.collision_object : r.closest_object;
  std::vector<int> involved;  // sensors the explanation names
  if (!r.safe) {
    const StopExplanation why = explain_stop(r, sensors, c.truth().collision, c.link_names());
    std::printf("unsafe: %s\n", why.text.c_str());
    std::printf("cause: %s\n", to_string(why.cause));
    std::printf("fix: %s\n", why.fix.c_str());
    if (why.sensor >= 0) involved.push_back(why.sensor);
  } else if (object >= 0) {
    const std::string zone = "zone " + std::to_string(r.closest_zone);
    std::printf("safe: the closest obstacle, fused object %d, is %s from %s%s%s\n", object,
                metres_text(r.min_distance).c_str(), zone.c_str(), members_text(members, sensors).c_str(),
                truth_text(c.truth().closest).c_str());
  } else {
    std::printf("safe: no obstacle near any safety zone (%d fused objects, all farther than the distance query looks)\n",
                r.fused);
  }
  for (const SegmentExplanation& e : members)
    if (e.sensor >= 0 && std::find(involved.begin(), involved.end(), e.sensor) == involved.end()) involved.push_back(e.sensor);
  const ObjectCounts n = count_objects(c.classes());
  std::printf("objects: %d fused — holding a true object %d, pseudo-objects %d, robot-adjacent leftovers %d, "
              "without ground truth %d, robot pieces (not obstacles) %d\n",
              r.fused, n.true_objects, n.pseudo, n.robot_adjacent, n.unknown, n.robot_pieces);

  if (!a.out.empty()) {
    std::filesystem::create_directories(a.out);
    for (size_t i = 0; i < sensors.size(); ++i) {
      const Sensor& s = sensors[i];
      std::vector<int> segments;
      for (const SegmentExplanation& e : members)
        if (e.sensor == static_cast<int>(i) && e.segment >= 0) segments.push_back(e.segment);
      const int zoom = a.zoom > 0 ? a.zoom : std::max(1, 640 / std::max(1, s.width()));
      const std::string path = (std::filesystem::path(a.out) / (s.name() + ".png")).string();
      // A pooled sensor is drawn as watched: its blocks, at their pooled readings.
      DepthImage watched;
      if (c.engine().pool(static_cast<int>(i)) > 1) {
        const auto pooled = c.engine().pooled_depth(static_cast<int>(i));
        watched.width = s.width();
        watched.height = s.height();
        watched.pixels.assign(pooled.begin(), pooled.end());
      }
      sensor_picture(s, watched.empty() ? c.depth()[i] : watched, c.engine().labels(static_cast<int>(i)), segments,
                     collision ? kCollisionSegment : kClosestSegment, zoom)
          .save(path);
      std::string which;
      for (const int g : segments) which += (which.empty() ? "" : ", ") + std::to_string(g);
      std::printf("picture: %s (%dx%d pixels at %dx; %s)\n", path.c_str(), s.width(), s.height(), zoom,
                  segments.empty() ? "no segment of the object" : ("segment " + which + " highlighted").c_str());
    }
    const std::string path = (std::filesystem::path(a.out) / "cell.png").string();
    draw_cell(c, CellPictureOptions{.size = 900, .marked_object = object}).save(path);
    std::printf("picture: %s (top and side views, fused object %d marked)\n", path.c_str(), object);
  }

  // The commissioning warnings about the sensors named, and the cell's own.
  const CellCheck check(c.scenario(), c.engine(), CellCheck::Options{.timed_cycles = 0});
  bool header = false;
  for (const CellWarning& w : check.warnings()) {
    if (w.sensor >= 0 && std::find(involved.begin(), involved.end(), w.sensor) == involved.end()) continue;
    if (!header) std::printf("cellwatch check says:\n");
    header = true;
    std::printf("  warning [%s] %s\n    fix: %s\n", w.check.c_str(), w.text.c_str(), w.fix.c_str());
  }
  if (!header) std::printf("cellwatch check: no warning about %s\n", involved.empty() ? "the cell" : "these sensors");
}

}  // namespace

void add_explain_command(CommandLine& app) {
  auto args = std::make_shared<ExplainArgs>();
  Command cmd = app.add_command(
      "explain",
      "Run one cycle of a scenario and say in words why it is safe or not: the colliding (or closest) fused object's "
      "segments per sensor, their kinds and pixels, its ground truth, the cause and its fix, and cellwatch check's "
      "warnings; with --out, per sensor its image with the segments highlighted and the cell's top and side views.");
  cmd.add_option("scenario", args->scenario, "Scenario YAML file").required().check(Check::existing_file());
  cmd.add_option("--frame", args->frame, "Frame number (time = frame / run.rate_hz)")
      .required()
      .check(Check::non_negative());
  cmd.add_option("--out", args->out, "Write the pictures into this directory (created)");
  cmd.add_option("--zoom", args->zoom, "Pixels per sensor pixel in the sensor pictures (default: about 640 wide)")
      .check(Check::range(1, 64));
  cmd.add_flag("--no-noise", args->no_noise, "Noise-free sensors");
  cmd.callback([args] { explain(*args); });
}

}  // namespace cellwatch::tools
