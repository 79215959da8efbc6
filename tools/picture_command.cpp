// cellwatch picture SCENARIO --frame N --out FILE.png: one cycle seen from above and from the side
// (tools/cell_picture.h): the surveilled space, the sensors, the true objects (simulation ground
// truth), the fused objects coloured by their class, the known volumes and the safety zones.
#include <cstdio>
#include <memory>
#include <string>

#include "engine/occupancy_map.h"
#include "tools/cell_picture.h"
#include "tools/command_line.h"
#include "tools/simulated_cycle.h"
#include "tools/text_format.h"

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

void picture(const PictureArgs& a) {
  const SimulatedCycle c(a.scenario, a.frame, !a.no_noise);
  const CycleReport& r = c.report();
  draw_cell(c, CellPictureOptions{.size = a.size}).save(a.out);
  const ObjectCounts n = count_objects(c.classes());
  std::printf("%s frame %d (t = %.2f s): %s; %d fused objects (%d pseudo, %d robot-adjacent), min distance %s -> %s\n",
              a.scenario.c_str(), a.frame, c.time(), r.safe ? "safe" : r.reason_text.c_str(), r.fused, n.pseudo,
              n.robot_adjacent, metres_text(r.min_distance).c_str(), a.out.c_str());
  std::printf("  top and side views with a legend and scale bars: pale blue S (clip box grey), green true objects, "
              "fused objects by class (red: holds a true object, violet: pseudo-object, brown: robot-adjacent "
              "leftover), orange known volumes, blue safety zones (darker: now), black sensors\n");
  if (!a.octomap.empty()) {
    const OccupancyMapStats m = write_occupancy_map(c.scenario().cell.sensors, c.depth(), c.engine().surveilled_bounds(),
                                                    a.resolution, a.octomap);
    std::printf("  occupancy map (diagnostic): %ld occupied, %ld free leaves at %.3g m -> %s\n", m.occupied_leaves,
                m.free_leaves, a.resolution, a.octomap.c_str());
  }
}

}  // namespace

void add_picture_command(CommandLine& app) {
  auto args = std::make_shared<PictureArgs>();
  Command cmd = app.add_command(
      "picture",
      "Run one cycle of a scenario and draw it from above and from the side as a PNG with a legend and scale bars: "
      "the surveilled space, sensors, true objects, fused objects (by the simulation's ground truth: red real, violet "
      "pseudo-objects, brown robot-adjacent leftovers), known volumes and safety zones.");
  cmd.add_option("scenario", args->scenario, "Scenario YAML file").required().check(Check::existing_file());
  cmd.add_option("--frame", args->frame, "Frame number (time = frame / run.rate_hz)")
      .show_default()
      .check(Check::non_negative());
  cmd.add_option("--out", args->out, "Output PNG file").required();
  cmd.add_option("--size", args->size, "Size of the views in pixels (their width or the top view's height, the longer)")
      .show_default()
      .check(Check::range(16, 16384));
  cmd.add_flag("--no-noise", args->no_noise, "Noise-free sensors");
  cmd.add_option("--octomap", args->octomap,
                  "Also write the frame's rays as an OctoMap occupancy tree (.bt) over S's bounds (diagnostic)");
  cmd.add_option("--resolution", args->resolution, "Octomap voxel size, metres")
      .show_default()
      .check(Check::positive());
  cmd.callback([args] { picture(*args); });
}

}  // namespace cellwatch::tools
