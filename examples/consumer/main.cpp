// An Engine built from a scenario, fed the scenario's simulated frames (its robot moving along its
// trajectory), printing each cycle's verdict and the last cycle's JSON line.
//   cellwatch_consumer SCENARIO [FRAMES]
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <span>
#include <vector>

#include "engine/engine.h"
#include "engine/report_json.h"
#include "engine/scenario.h"
#include "robot/model_library.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "sensors/config_error.h"

int main(int argc, char** argv) {
  using namespace cellwatch;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO [FRAMES]\n", argv[0]);
    return 2;
  }
  try {
    const int frames = argc > 2 ? std::atoi(argv[2]) : 5;
    Scenario sc = load_scenario(argv[1]);
    Engine engine(sc.engine);
    CellSimulation sim(sc.cell);
    std::optional<SimulatedRobot> robot;
    if (sc.robot) robot.emplace(sim, *sc.robot);
    std::printf("data: %s\n", data_directory().c_str());

    std::vector<DepthImage> depth;
    std::vector<IdImage> ids;
    std::vector<SensorFrame> inputs(sc.cell.sensors.size());
    JointConfigurations lookahead;
    const CycleReport* last = nullptr;
    for (int k = 0; k < frames; ++k) {
      const double t = sc.cell.run.frame_time(k);
      sim.render_frame(k, depth, ids);  // also moves the robot to its configuration at t
      for (size_t i = 0; i < inputs.size(); ++i) inputs[i] = {depth[i].pixels, t};
      CycleInput in{t, inputs, {}, {}};
      if (robot) {
        in.q_now = robot->q();
        sc.robot->trajectory.lookahead(t, sc.robot->lookahead, lookahead);
        if (lookahead.count() > 0)
          in.lookahead = {lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof())};
      }
      const CycleReport& r = engine.process(in);
      std::printf("cycle %d t=%.3f %s%s%s min_distance=%.3f velocity_scale=%.3f fused=%d\n", k, t,
                  r.safe ? "safe" : "UNSAFE", r.safe ? "" : ": ", r.reason_text.c_str(), r.min_distance,
                  r.velocity_scale, r.fused);
      last = &r;
    }
    if (last) std::printf("%s\n", to_json_line(*last, false).c_str());
    return 0;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
