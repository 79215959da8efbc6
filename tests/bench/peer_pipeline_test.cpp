// The MoveIt-style peer (bench/peer_pipeline.h) is a fair competitor only if it is correct where it
// can be: its distance to an object a camera sees must match the true distance within the map's
// resolution. And where it cannot be: an object in space no sensor sees (scenarios/
// hidden_approach.yaml) is free space to it, while cellwatch stops.
#include "bench/peer_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/ground_truth.h"
#include "engine/scenario.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

// One noise-free camera sees a 0.3 m box beside the RX130 (standing straight up) and the robot;
// nothing else returns a reading (so no ray crosses the whole cell: the test stays cheap).
Scenario box_scenario() {
  const std::string text = R"(
cell: {clip_box: {min: [0.0, 0.0, 0.1], max: [4.0, 4.0, 2.7]}}
sensors:
  - {name: cam0, resolution: [160, 120], fov_deg: 40, depth: radial, range: [0.2, 7.5],
     pose: {position: [0.8, 0.6, 2.0], look_at: [2.75, 2.0, 1.2]}}
robot:
  model: builtin:rx130
  base: {position: [2.0, 2.0, 0.0]}
  trajectory: [{t: 0.0, q: [0, 0, 0, 0, 0, 0]}]
  lookahead: {count: 2, dt: 0.05}
  safety_margin: 0.1
objects:
  - {name: box, box: {center: [2.8, 2.0, 1.2], size: [0.3, 0.3, 0.3]}}
)";
  Scenario sc{parse_cell_scenario(ConfigNode::parse(text, "box_scenario")), std::nullopt, {}};
  sc.robot.emplace(load_robot_config(sc.cell.robot));
  sc.engine = make_engine_config(sc.cell, sc.robot);
  return sc;
}

// Frame k of a scenario as an Engine input (the images and lookahead live in the caller's buffers).
struct Frame {
  std::vector<DepthImage> depth;
  std::vector<IdImage> ids;
  std::vector<SensorFrame> inputs;
  JointConfigurations lookahead;
  std::vector<double> q;

  CycleInput render(const Scenario& sc, CellSimulation& sim, SimulatedRobot& robot, int k, bool noise) {
    const double t = sc.cell.run.frame_time(k);
    sim.render_frame(k, depth, ids, noise);
    inputs.clear();
    for (const DepthImage& d : depth) inputs.push_back({d.pixels, t});
    q.assign(robot.q().begin(), robot.q().end());
    sc.robot->trajectory.lookahead(t, sc.robot->lookahead, lookahead);
    return {t, inputs, q,
            std::span<const double>(lookahead[0].data(), static_cast<size_t>(lookahead.count() * lookahead.dof()))};
  }
};

TEST(PeerPipeline, DistanceToABoxOneCameraSeesIsTheTrueOneWithinTheResolution) {
  const Scenario sc = box_scenario();
  const Engine engine(sc.engine);  // for S, which the ground truth's objects must lie in
  CellSimulation sim(sc.cell);
  SimulatedRobot robot(sim, *sc.robot);
  Frame frame;
  const CycleInput in = frame.render(sc, sim, robot, 0, false);
  GroundTruth truth(sc.cell, &*sc.robot, sc.engine.known_objects, engine.surveilled_space());
  truth.set_time(in.time, in.q_now);
  for (const double res : {0.02, 0.05}) {
    PeerPipeline peer({.resolution = res, .max_range = 0, .crop = sc.cell.clip_box}, sc.engine);
    const PeerPipeline::Result& r = peer.process(in);
    const double true_d = truth.object_distance(peer.zones());
    ASSERT_TRUE(std::isfinite(true_d));
    ASSERT_GT(true_d, 0.1);
    // Occupied leaves hold sampled surface points: no nearer than a leaf diagonal below the truth,
    // no farther than the pixel spacing on the box (~1 cm here) above it. The robot's own pixels
    // are filtered: a robot voxel would put the distance at 0.
    EXPECT_FALSE(r.collision) << res;
    EXPECT_GE(r.min_distance, true_d - std::sqrt(3.0) * res) << res;
    EXPECT_LE(r.min_distance, true_d + 0.02) << res;
    EXPECT_GT(peer.occupied_leaves(), 0) << res;
    EXPECT_FALSE(peer.occupied({2.0, 2.0, 2.3})) << res;  // above the robot: nothing there
  }
}

// scenarios/hidden_approach.yaml at t = 6 s: the cart stands behind the cabinet, hidden from both
// cameras, and the tool's zone reaches into it. cellwatch stops; the peer, to which unknown space
// is free, reports the way clear.
TEST(PeerPipeline, HiddenApproachCellwatchStopsThePeerMissesIt) {
  // One cycle of this scene costs about a second in Release (64 fused objects, most of them hidden
  // space) and many in a sanitizer Debug build: there it runs only when scaled up.
  if (testing::property_cases(100) < 100) GTEST_SKIP() << "Release only (or CELLWATCH_PROPERTY_SCALE >= 10)";
  Scenario sc = load_scenario(testing::source_path("scenarios/hidden_approach.yaml"));
  sc.engine.threads = 1;
  Engine engine(sc.engine);
  CellSimulation sim(sc.cell);
  SimulatedRobot robot(sim, *sc.robot);
  Frame frame;
  const int k = 90;
  const CycleInput in = frame.render(sc, sim, robot, k, true);
  int cart = -1;
  for (size_t o = 0; o < sc.cell.objects.size(); ++o)
    if (sc.cell.objects[o].name() == "cart") cart = static_cast<int>(o);
  ASSERT_GE(cart, 0);
  for (const IdImage& ids : frame.ids)
    for (const std::int32_t id : ids.pixels) ASSERT_NE(id, cart) << "the cart must be hidden from every sensor";

  const CycleReport& r = engine.process(in);
  PeerPipeline peer({.resolution = 0.05, .max_range = 0, .crop = sc.cell.clip_box}, sc.engine);
  const PeerPipeline::Result& p = peer.process(in);
  GroundTruth truth(sc.cell, &*sc.robot, sc.engine.known_objects, engine.surveilled_space());
  truth.set_time(in.time, in.q_now);
  const double true_d = truth.object_distance(peer.zones());
  EXPECT_LE(true_d, 0.0) << "the tool's zone must reach into the cart";
  EXPECT_FALSE(r.safe);
  EXPECT_TRUE(r.collision);
  EXPECT_FALSE(p.collision);
  EXPECT_GT(p.min_distance, true_d + 0.1);
}

}  // namespace
}  // namespace cellwatch
