// cellwatch render SCENARIO --frame N --out DIR [--no-noise]: the simulated sensors' view of one
// frame (objects and the robot at its trajectory's configuration), as files a program reads (16-bit
// depth PNG in millimetres, id PNG, calibration) and a picture a person reads (false-colour depth
// with object outlines).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robot/robot_config.h"
#include "robot/simulated_robot.h"
#include "sensors/calibration.h"
#include "sensors/cell_scenario.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"
#include "sensors/depth_picture.h"
#include "sensors/image_io.h"
#include "tools/command_line.h"

namespace cellwatch::tools {

namespace {

struct RenderArgs {
  std::string scenario;
  int frame = 0;
  std::string out;
  bool no_noise = false;
  int scale = 0;  // 0: automatic
  std::vector<double> colour_range;
};

void render(const RenderArgs& a) {
  const CellScenario scenario = load_cell_scenario(a.scenario);
  if (a.frame < 0 || a.frame >= scenario.run.frames)
    throw ConfigError("--frame " + std::to_string(a.frame) + ": " + a.scenario + " has frames 0.." +
                      std::to_string(scenario.run.frames - 1));
  if (!a.colour_range.empty() && !(a.colour_range[1] > a.colour_range[0]))
    throw ConfigError("--colour-range: expected NEAR < FAR");
  CellSimulation sim(scenario);
  // The robot's links join the world with ids after the objects', posed at q(t) of its trajectory.
  std::optional<RobotConfig> robot;
  std::optional<SimulatedRobot> simulated_robot;
  if (scenario.robot.exists()) {
    robot.emplace(load_robot_config(scenario.robot));
    simulated_robot.emplace(sim, *robot);
  }
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  sim.render_frame(a.frame, depth, ids, !a.no_noise);

  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) throw ConfigError(a.out + ": cannot create directory: " + ec.message());
  const double t = scenario.run.frame_time(a.frame);
  std::printf("%s frame %d (t = %.3f s)%s -> %s\n", a.scenario.c_str(), a.frame, t, a.no_noise ? ", no noise" : "",
              a.out.c_str());
  std::vector<uint8_t> rgb;
  for (size_t i = 0; i < depth.size(); ++i) {
    const Sensor& s = scenario.sensors[i];
    const std::string base = (std::filesystem::path(a.out) / s.name()).string();
    write_depth_png(base + "_depth.png", depth[i]);
    write_id_png(base + "_ids.png", ids[i]);
    write_calibration(base + ".yaml", s);

    PictureOptions pic;
    if (!a.colour_range.empty()) {
      pic.near = a.colour_range[0];
      pic.far = a.colour_range[1];
    } else if (!depth_quantiles(depth[i], 0.01, 0.99, pic.near, pic.far)) {
      pic.near = s.min_range();
      pic.far = s.max_range();
    }
    pic.scale = a.scale > 0 ? a.scale : std::max(1, (480 + s.width() - 1) / s.width());
    int w = 0, h = 0;
    depth_picture(depth[i], &ids[i], pic, rgb, w, h);
    write_rgb_png(base + "_color.png", w, h, rgb);

    int valid = 0;
    std::map<int, int> per_id;
    for (size_t k = 0; k < depth[i].size(); ++k) {
      valid += std::isnan(depth[i].pixels[k]) ? 0 : 1;
      if (ids[i].pixels[k] != kNoId) ++per_id[ids[i].pixels[k]];
    }
    std::printf("  %s: %dx%d %s, %d/%zu valid, colours %.2f m (indigo) .. %.2f m (dark red); %s_{depth,ids,color}.png\n",
                s.name().c_str(), s.width(), s.height(), to_string(s.depth_kind()), valid, depth[i].size(), pic.near,
                pic.far, s.name().c_str());
    std::string seen;
    for (const auto& [id, count] : per_id) {
      const int link = simulated_robot ? simulated_robot->parts().link_of_id(id) : -1;
      const std::string name = id < static_cast<int>(scenario.objects.size()) ? scenario.objects[static_cast<size_t>(id)].name()
                               : link >= 0 ? "robot " + robot->model->link(link).name
                                           : "part " + std::to_string(id);
      seen += (seen.empty() ? "" : ", ") + name + " " + std::to_string(count);
    }
    std::printf("    pixels per object: %s\n", seen.empty() ? "(none)" : seen.c_str());
  }
}

}  // namespace

void add_render_command(CommandLine& app) {
  auto args = std::make_shared<RenderArgs>();
  Command cmd = app.add_command(
      "render",
      "Render one frame of a scenario's simulated sensors. Writes per sensor: NAME_depth.png (16-bit, "
      "millimetres, 0 = invalid), NAME_ids.png (16-bit, object id + 1, 0 = nothing), NAME_color.png "
      "(false colour: indigo near, dark red far, black invalid, white object outlines) and NAME.yaml (calibration).");
  cmd.add_option("scenario", args->scenario, "Scenario YAML file").required().check(Check::existing_file());
  cmd.add_option("--frame", args->frame, "Frame number (time = frame / run.rate_hz)")
      .show_default()
      .check(Check::non_negative());
  cmd.add_option("--out", args->out, "Output directory (created if missing)").required();
  cmd.add_flag("--no-noise", args->no_noise, "Exact depth, without the sensors' noise models");
  cmd.add_option("--scale", args->scale, "Upscaling of the colour picture (default: to >= 480 pixels wide)")
      .check(Check::range(1, 64));
  cmd.add_option("--colour-range", args->colour_range,
                  "NEAR FAR: metres mapped to the colour map's ends (default: 1st..99th percentile of the valid depths)")
      .expected(2);
  cmd.callback([args] { render(*args); });
}

}  // namespace cellwatch::tools
