// `cellwatch render` end to end: the written 16-bit depth PNGs match the scene geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <unistd.h>

#include "robot/robot_config.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_scenario.h"
#include "sensors/cell_simulation.h"
#include "sensors/image_io.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

std::string run(const std::string& args) {
  const auto out = std::filesystem::temp_directory_path() / ("cellwatch_render_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(CELLWATCH_BINARY) + " render " + args + " --out " + out.string() + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out.string();
}

TEST(RenderCommand, PaperCellDepthPngsMatchTheSceneGeometry) {
  const std::string scenario = testing::source_path("scenarios/paper_cell.yaml");
  const std::string out = run(scenario + " --frame 330 --no-noise");
  const CellScenario sc = load_cell_scenario(scenario);
  CellSimulation sim(sc);
  const RobotConfig robot = load_robot_config(sc.robot);
  const SimulatedRobot simulated_robot(sim, robot);
  std::vector<DepthImage> exact;
  std::vector<IdImage> ids;
  sim.render_frame(330, exact, ids, false);
  ASSERT_EQ(sc.sensors.size(), 2u);
  for (size_t i = 0; i < sc.sensors.size(); ++i) {
    const std::string base = out + "/" + sc.sensors[i].name();
    const DepthImage png = read_depth_png(base + "_depth.png");
    ASSERT_EQ(png.width, 160);
    ASSERT_EQ(png.height, 120);
    IdImage png_ids;
    read_id_png(base + "_ids.png", png_ids);
    EXPECT_EQ(png_ids.pixels, ids[i].pixels);
    int valid = 0, robot_pixels = 0;
    for (int v = 0; v < 120; ++v)
      for (int u = 0; u < 160; ++u) {
        const float d = png.at(u, v);
        if (std::isnan(exact[i].at(u, v))) {
          EXPECT_TRUE(std::isnan(d));
          continue;
        }
        ++valid;
        ASSERT_FALSE(std::isnan(d));
        EXPECT_NEAR(d, exact[i].at(u, v), 0.0005 + 1e-6);  // millimetre quantisation
        // The pixel's 3D point lies on the surface of the object it shows (or shows the robot).
        const Vec3 p = sc.sensors[i].point_W(u, v, d);
        const int id = ids[i].at(u, v);
        if (simulated_robot.parts().link_of_id(id) >= 0) {
          ++robot_pixels;
          continue;
        }
        ASSERT_LT(id, static_cast<int>(sc.objects.size()));
        EXPECT_LT(std::fabs(sc.objects[static_cast<size_t>(id)].signed_distance(p, sc.run.frame_time(330))), 0.0006);
      }
    EXPECT_GT(valid, 19000);
    EXPECT_GT(robot_pixels, 100);  // the robot is in view
    EXPECT_TRUE(std::filesystem::exists(base + "_color.png"));
    EXPECT_TRUE(std::filesystem::exists(base + ".yaml"));
  }
  std::filesystem::remove_all(out);
}

TEST(RenderCommand, ErrorsExitNonZero) {
  const std::string bad = std::string(CELLWATCH_BINARY) + " render " + testing::source_path("scenarios/paper_cell.yaml") +
                          " --frame 5000 --out /tmp/cellwatch_render_bad 2> /dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

}  // namespace
}  // namespace cellwatch
