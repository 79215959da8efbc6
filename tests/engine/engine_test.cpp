// The cycle end to end (Engine, scenarios, simulation): invalid input, the robot alone, the paper's
// experiments and Fig. 2, against the simulation's ground truth.
#include "engine/engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>

#include "engine/ground_truth.h"
#include "engine/scenario.h"
#include "kernels/distance.h"
#include "robot/link_geometry.h"
#include "robot/model_library.h"
#include "robot/safety_zones.h"
#include "robot/simulated_robot.h"
#include "sensors/cell_simulation.h"
#include "sensors/look_at.h"
#include "sensors/raycast_scene.h"
#include "sensors/surveilled_space.h"
#include "tests/engine/scenario_rig.h"
#include "tests/engine/scene_support.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using Rig = testing::ScenarioRig;

TEST(Engine, InvalidInputMakesTheCycleUnsafeWithItsReason) {
  Rig rig("scenarios/paper_cell.yaml");
  ASSERT_TRUE(rig.cycle(0, false).safe);
  struct Case {
    const char* what;
    UnsafeReason reason;
    const char* names;  // what the reason text must mention
  };
  auto expect_unsafe = [&](const CycleInput& in, UnsafeReason why, const std::string& names) {
    const CycleReport& r = rig.engine.process(in);
    EXPECT_FALSE(r.safe);
    EXPECT_EQ(r.reason, why) << r.reason_text;
    EXPECT_NE(r.reason_text.find(names), std::string::npos) << r.reason_text;
    EXPECT_EQ(r.velocity_scale, 0);
    EXPECT_EQ(r.ssm_speed_mps, 0);
  };
  CycleInput in = rig.input(1, false);
  const std::vector<SensorFrame> good(in.frames.begin(), in.frames.end());

  std::vector<SensorFrame> frames = good;
  in.frames = std::span<const SensorFrame>(frames.data(), 1);
  expect_unsafe(in, UnsafeReason::frame_missing, "expected 2 frames, got 1");
  in.frames = frames;
  frames[1].depth = {};
  expect_unsafe(in, UnsafeReason::frame_missing, "sensor cam1: no frame");
  frames = good;
  frames[0].depth = frames[0].depth.first(100);
  expect_unsafe(in, UnsafeReason::frame_size, "sensor cam0: frame has 100 pixels, expected 19200");
  frames = good;
  frames[1].timestamp -= 0.5;
  expect_unsafe(in, UnsafeReason::frame_stale, "sensor cam1");
  frames[1].timestamp = std::numeric_limits<double>::quiet_NaN();
  expect_unsafe(in, UnsafeReason::frame_stale, "sensor cam1");
  frames = good;
  const std::vector<double> q(in.q_now.begin(), in.q_now.end());
  std::vector<double> bad_q = q;
  bad_q[2] = std::numeric_limits<double>::infinity();
  in.q_now = bad_q;
  expect_unsafe(in, UnsafeReason::joint_state, "joint state: joint 3 of 6 is inf");
  in.q_now = std::span<const double>(q.data(), 5);
  expect_unsafe(in, UnsafeReason::joint_state, "joint state: expected 6 values, got 5");
  in.q_now = q;
  const auto lookahead = in.lookahead;
  in.lookahead = lookahead.first(lookahead.size() - 1);
  expect_unsafe(in, UnsafeReason::joint_state, "lookahead: expected a multiple of 6 values");
  std::vector<double> bad_lookahead(lookahead.begin(), lookahead.end());
  bad_lookahead[6 + 4] = std::numeric_limits<double>::quiet_NaN();
  in.lookahead = bad_lookahead;
  expect_unsafe(in, UnsafeReason::joint_state, "lookahead: configuration 2, joint 5 is nan");
  // An all-invalid frame is a covered or blinded camera (CameraIntegrity); without that check it
  // is a sensor that sees nothing: everything it could hide is occupied, so the zones collide.
  in.lookahead = lookahead;
  // (Blinded is judged against the valid pixels the camera had while its reference was learned.)
  for (int k = 0; k < rig.sc.engine.integrity.learn_frames; ++k) ASSERT_TRUE(rig.engine.process(in).safe);
  std::vector<float> blind(good[0].depth.size(), std::numeric_limits<float>::quiet_NaN());
  frames[0].depth = blind;
  const CycleReport& r = rig.engine.process(in);
  EXPECT_FALSE(r.safe);
  EXPECT_EQ(r.reason, UnsafeReason::camera_blinded);
  EXPECT_NE(r.reason_text.find("sensor cam0"), std::string::npos) << r.reason_text;
  EngineConfig unchecked = rig.sc.engine;
  unchecked.integrity.enabled = false;
  Engine plain(unchecked);
  EXPECT_EQ(plain.process(in).reason, UnsafeReason::collision);
  // And the engine recovers with good input.
  frames = good;
  EXPECT_TRUE(rig.engine.process(in).safe);
}

// The per-cycle path allocates nothing once warmed up: every buffer keeps its capacity (TBB,
// Embree and the report included; in Release every malloc counts, under a sanitizer operator new).
TEST(Engine, NoHeapAllocationOnceWarmedUp) {
  Rig rig("scenarios/paper_cell.yaml");
  struct Frame {
    double t;
    std::vector<std::vector<float>> depth;
    std::vector<double> q, lookahead;
  };
  std::vector<Frame> frames;  // the worker walks in at 20 s: collisions and pseudo-objects too
  for (int f = 0; f < 450; f += 30) {
    const CycleInput in = rig.input(f, true);
    Frame& fr = frames.emplace_back(Frame{in.time, {}, {in.q_now.begin(), in.q_now.end()},
                                          {in.lookahead.begin(), in.lookahead.end()}});
    for (const SensorFrame& s : in.frames) fr.depth.emplace_back(s.depth.begin(), s.depth.end());
  }
  std::vector<SensorFrame> inputs(frames[0].depth.size());
  double t = 0;
  int safe = 0, unsafe = 0;
  auto pass = [&] {
    for (const Frame& fr : frames) {
      t += 1.0 / 15;  // time runs on; frames repeat
      for (size_t i = 0; i < inputs.size(); ++i) inputs[i] = {fr.depth[i], t};
      const CycleReport& r = rig.engine.process({t, inputs, fr.q, fr.lookahead});
      (r.safe ? safe : unsafe) += 1;
    }
  };
  pass();
  pass();
  safe = unsafe = 0;
  const auto before = testing::allocation_count();
  pass();
  EXPECT_EQ(testing::allocation_count() - before, 0u) << (testing::counts_every_malloc() ? "malloc" : "operator new");
  EXPECT_GT(safe, 0);
  EXPECT_GT(unsafe, 0);  // the unsafe path (collisions) is allocation-free too
}

// The four 640x480 cameras watched in 4x4 blocks (engine.pool): the stages, labels and pooled
// frames at 160x120, frames still given at 640x480, and the cycle allocation-free once warmed up.
// A block size that does not divide the resolution fails at load, naming the key and the sensor.
TEST(Engine, APooledCameraIsWatchedInBlocksWithoutAllocating) {
  const auto write = [](int k) {
    const std::string path = testing::scenario_with_engine_lines(
        "scenarios/four_640x480.yaml", "  pool: " + std::to_string(k) + "\n", "pool" + std::to_string(k) + ".yaml");
    EXPECT_FALSE(path.empty());
    return path;
  };
  try {
    (void)load_scenario(write(3));
    ADD_FAILURE() << "pool 3 loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("engine.pool: sensor 'cam0': pool 3 must be >= 1 and divide the resolution 640 x 480"),
              std::string::npos)
        << e.what();
  }
  Rig rig(write(4));
  ASSERT_EQ(rig.engine.sensors().size(), 4u);
  std::vector<std::vector<std::vector<float>>> frames;
  std::vector<std::vector<double>> q;
  for (int f = 0; f < 3; ++f) {
    const CycleInput& c = rig.input(f * 20, true);
    q.emplace_back(c.q_now.begin(), c.q_now.end());
    auto& fr = frames.emplace_back();
    for (const SensorFrame& s : c.frames) fr.emplace_back(s.depth.begin(), s.depth.end());
  }
  std::vector<SensorFrame> inputs(4);
  double t = 0;
  int cycles = 0;
  auto pass = [&] {
    for (size_t f = 0; f < frames.size(); ++f, ++cycles) {
      t += 1.0 / 15;
      for (size_t i = 0; i < inputs.size(); ++i) inputs[i] = {frames[f][i], t};
      const CycleReport& r = rig.engine.process({t, inputs, q[f], {}});
      ASSERT_NE(r.reason, UnsafeReason::frame_size) << r.reason_text;
      for (int i = 0; i < 4; ++i) {
        ASSERT_EQ(rig.engine.pool(i), 4);
        ASSERT_EQ(rig.engine.sensors()[i].width(), 160);
        ASSERT_EQ(rig.engine.labels(i).size(), 160u * 120u);
        ASSERT_EQ(rig.engine.pooled_depth(i).size(), 160u * 120u);
        EXPECT_GT(r.segments[i], 0);
      }
    }
  };
  pass();
  pass();
  const auto before = testing::allocation_count();
  pass();
  EXPECT_EQ(testing::allocation_count() - before, 0u) << (testing::counts_every_malloc() ? "malloc" : "operator new");
}

// Bad input allocates nothing either (the reason text is written into the report's reserved
// buffer): a camera that drops out or a corrupted joint state must not make the cycle slower.
TEST(Engine, UnsafeInputAllocatesNothing) {
  Rig rig("scenarios/paper_cell.yaml");
  CycleInput in = rig.input(1, false);
  std::vector<SensorFrame> frames(in.frames.begin(), in.frames.end());
  const std::vector<SensorFrame> good = frames;
  std::vector<double> q(in.q_now.begin(), in.q_now.end()), lookahead(in.lookahead.begin(), in.lookahead.end());
  const std::vector<double> good_q = q, good_lookahead = lookahead;
  in.frames = frames;
  in.q_now = q;
  in.lookahead = lookahead;
  int unsafe = 0;
  auto faults = [&] {
    const auto reset = [&] {
      frames = good;
      q = good_q;
      lookahead = good_lookahead;
      in.frames = frames;
    };
    const auto run = [&] { unsafe += rig.engine.process(in).safe ? 0 : 1; };
    in.frames = std::span<const SensorFrame>(frames.data(), 1);
    run();  // a frame missing
    reset();
    frames[1].timestamp -= 0.5;
    run();  // stale
    reset();
    frames[0].depth = frames[0].depth.first(100);
    run();  // wrongly sized
    reset();
    q[2] = std::numeric_limits<double>::quiet_NaN();
    run();  // a corrupted joint state
    reset();
    lookahead[7] = std::numeric_limits<double>::infinity();
    run();
    reset();
    run();  // and good again
  };
  faults();
  faults();
  unsafe = 0;
  const auto before = testing::allocation_count();
  faults();
  EXPECT_EQ(testing::allocation_count() - before, 0u) << (testing::counts_every_malloc() ? "malloc" : "operator new");
  EXPECT_EQ(unsafe, 5);
}

// The voxel layer is this cycle's: an engine that ran other frames before marks exactly the
// voxels a fresh one marks (marks that added up over cycles would hide pruning and self-check).
TEST(Engine, TheVoxelLayerKeepsNothingFromTheLastCycle) {
  Rig warm("scenarios/paper_cell.yaml"), fresh("scenarios/paper_cell.yaml");
  for (int f = 0; f < 300; f += 60) warm.cycle(f, false);
  const long marked = warm.cycle(330, false).voxels_marked;
  EXPECT_GT(marked, 0);
  EXPECT_EQ(fresh.cycle(330, false).voxels_marked, marked);
}

TEST(Engine, TheRobotAloneIsNeverAnObstacle) {
  // Random configurations of a robot alone in a cell (floor and walls far away), 2 to 4 sensors
  // around it, noise-free: no collision, and no obstacle within known_extent of the robot.
  for (const char* name : {"rx130", "ur10e"}) {
    auto model = std::make_shared<const RobotModel>(load_builtin_robot(name));
    const int cases = testing::property_cases(600);
    for (int iter = 0; iter < cases; ++iter) {
      if (!testing::property_case_selected(iter)) continue;
      auto rng = testing::case_rng(iter);
      const testing::RobotCell cell = testing::random_robot_cell(rng, model, 0);
      const EngineConfig& c = cell.config;
      const std::vector<double>& q = cell.q;
      Engine engine(c);
      std::vector<SensorFrame> frames;
      for (const DepthImage& d : cell.depth) frames.push_back({d.pixels, 0.0});
      const CycleReport& r = engine.process({0.0, frames, q, {}});
      EXPECT_FALSE(r.collision) << name << " " << testing::case_label(iter) << ": " << r.reason_text;
      if (r.closest_object >= 0 && std::getenv("DBG")) {
        const FusedObject& o = r.fused_objects[r.closest_object];
        std::printf("closest %d of %zu fused, distance %g, zone %d\n", r.closest_object, r.fused_objects.size(), r.min_distance, r.closest_zone);
        for (size_t s = 0; s < o.tuple.size(); ++s) {
          const ShadowHull& h = engine.hulls(static_cast<int>(s))[o.tuple[s]];
          const auto labels = engine.labels(static_cast<int>(s));
          const auto near = engine.near_depth(static_cast<int>(s));
          const int w = engine.sensors()[s].width();
          std::printf("  sensor %zu hull %d link %d pixels %d:", s, o.tuple[s], h.link, h.pixels);
          int shown = 0;
          for (size_t p = 0; p < labels.size() && shown < 12; ++p)
            if (labels[p] == o.tuple[s] + 1) { std::printf(" (%zu,%zu) %.3f/%.3f", p % w, p / w, cell.depth[s].pixels[p], near[p]); ++shown; }
          std::printf("\n");
        }
        const Aabb b = o.polytope.bounds();
        std::printf("  object bounds %.2f %.2f %.2f - %.2f %.2f %.2f\n", b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
        const Vec3 pt = r.closest_point_object;
        std::printf("  closest point %.3f %.3f %.3f explained %d all_known %d\n", pt.x, pt.y, pt.z, engine.explained(pt), o.all_known);
        for (size_t s = 0; s < o.tuple.size(); ++s) {
          int in = 0;
          for (const ShadowHull& h : engine.known_hulls(static_cast<int>(s))) in += h.polytope.contains(pt, 1e-6);
          std::printf("  sensor %zu: in %d known hulls of %zu; in S %d\n", s, in, engine.known_hulls(static_cast<int>(s)).size(), engine.surveilled_space().contains(pt, 1e-6));
        }
      }
      if (r.collision && std::getenv("DBG")) {
        const FusedObject& o = r.fused_objects[r.collision_object];
        std::printf("all_known %d; zone link %d\n", o.all_known, 0);
        for (size_t s = 0; s < o.tuple.size(); ++s) {
          if (o.tuple[s] < 0) continue;  // a cover: not intersected with this sensor
          const ShadowHull& h = engine.hulls(static_cast<int>(s))[o.tuple[s]];
          std::printf("  sensor %zu hull %d link %d pixels %d\n", s, o.tuple[s], h.link, h.pixels);
        }
        const Aabb b = o.polytope.bounds();
        std::printf("  object bounds %.2f %.2f %.2f - %.2f %.2f %.2f; known %d\n", b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z, r.known);
      }
      EXPECT_TRUE(r.safe) << r.reason_text;
      // Unexplained space lies beyond known_extent of the link boxes; a zone reaches at most the
      // ball cover's circumradius times the margin beyond its link.
      const double zone_reach = unit_ball_cover(kInflationSubdivisions).circumradius * c.safety_margin;
      EXPECT_GE(r.min_distance, c.known_extent - zone_reach - 1e-6) << name << " " << testing::case_label(iter);
      // The robot was seen and explained: as pieces, or as tuples a body box held unintersected.
      EXPECT_GT(r.robot_pieces + r.fusion_body_boxed, 0);
    }
  }
}

TEST(Engine, StaticBoxesGiveASteadyDistance) {
  // The paper's static experiment with sensor noise: the distance holds within a few centimetres,
  // never above the true one.
  Rig rig("tests/engine/data/static_boxes.yaml");
  GroundTruth truth(rig.sc.cell, &*rig.sc.robot, rig.sc.engine.known_objects, rig.engine.surveilled_space());
  std::vector<double> d;
  for (int k = 0; k < rig.sc.cell.run.frames; ++k) {
    const CycleReport& r = rig.cycle(k, true);
    ASSERT_TRUE(r.safe) << "frame " << k << ": " << r.reason_text;
    truth.set_time(r.time, rig.robot->q());
    const double true_distance = truth.object_distance(r.safety_zones);
    ASSERT_TRUE(std::isfinite(r.min_distance));
    EXPECT_LE(r.min_distance, true_distance + 1e-6) << "frame " << k;
    d.push_back(r.min_distance);
  }
  const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
  EXPECT_LT(*hi - *lo, 0.05) << "from " << *lo << " to " << *hi;
  EXPECT_GT(*lo, 0.05);
}

TEST(Engine, APersonCrossingGivesAFallingDistanceAndACollision) {
  // The paper's dynamic experiment: a person walks past the (still) robot, with sensor noise. The
  // distance falls as the person approaches, then a zone meets the person.
  Rig rig("tests/engine/data/person_crossing.yaml");
  GroundTruth truth(rig.sc.cell, &*rig.sc.robot, rig.sc.engine.known_objects, rig.engine.surveilled_space());
  std::vector<double> t, d;
  int first_collision = -1;
  for (int k = 0; k < rig.sc.cell.run.frames && first_collision < 0; ++k) {
    const CycleReport& r = rig.cycle(k, true);
    if (r.collision) {
      first_collision = k;
      // The person is in the colliding object: the collision is real.
      truth.set_time(r.time, rig.robot->q());
      std::vector<GroundTruth::Kind> kinds;
      truth.classify(r.fused_objects, kinds);
      EXPECT_EQ(kinds[r.collision_object], GroundTruth::Kind::object);
      EXPECT_LT(truth.object_distance(r.safety_zones), 0.3);
    } else if (r.safe && std::isfinite(r.min_distance)) {
      t.push_back(r.time);
      d.push_back(r.min_distance);
    }
  }
  ASSERT_GE(first_collision, 0) << "no collision as the person walks by";
  ASSERT_GE(d.size(), 10u);
  // Falling: least-squares slope over the approach is negative, and the last distance is far
  // below the first.
  double mt = 0, md = 0, num = 0, den = 0;
  const double n = static_cast<double>(d.size());
  for (size_t i = 0; i < d.size(); ++i) mt += t[i] / n, md += d[i] / n;
  for (size_t i = 0; i < d.size(); ++i) num += (t[i] - mt) * (d[i] - md), den += (t[i] - mt) * (t[i] - mt);
  EXPECT_LT(num / den, -0.3) << "m/s";
  EXPECT_LT(d.back(), 0.5 * d.front());
}

TEST(Engine, TwoObjectsSeenByTwoSensorsGiveAPseudoObject) {
  // Fig. 2 of the paper.
  Rig rig("tests/engine/data/pseudo_object.yaml");
  const CycleReport& r = rig.cycle(0, false);
  ASSERT_TRUE(r.safe);
  GroundTruth truth(rig.sc.cell, nullptr, {}, rig.engine.surveilled_space());
  truth.set_time(0, {});
  std::vector<GroundTruth::Kind> kinds;
  truth.classify(r.fused_objects, kinds);
  int pseudo = 0, real = 0;
  for (const auto k : kinds) (k == GroundTruth::Kind::pseudo ? pseudo : real) += 1;
  EXPECT_EQ(real, 2);    // one per box
  EXPECT_GE(pseudo, 1);  // the crossing shadows
  // One of them lies where the shadows cross, around (1.3, 3.0) near the floor; the others are
  // slivers a margin above the box tops (the footprint margin at work).
  bool crossing = false;
  for (size_t j = 0; j < kinds.size(); ++j)
    crossing = crossing || (kinds[j] == GroundTruth::Kind::pseudo && r.fused_objects[j].polytope.contains({1.3, 3.0, 0.3}));
  EXPECT_TRUE(crossing);
}

TEST(Engine, SweptZonesCatchAThinObstacleBetweenTwoLookaheadSamples) {
  // tests/engine/data/fast_sweep.yaml: a pole exactly between two lookahead samples of a fast base
  // rotation. The premise, checked: no zone at a sample comes within 8 cm of the pole, while the
  // wrist passes through it halfway. Samples alone see nothing; swept zones give the collision.
  Rig rig("tests/engine/data/fast_sweep.yaml");
  const CycleInput in = rig.input(0, false);
  const RobotModel& m = *rig.sc.robot->model;
  const int dof = m.dof();
  ASSERT_EQ(in.lookahead.size(), static_cast<size_t>(2 * dof));
  const Vec3 pole{2.6788, 2.2870, 0.8};
  SafetyZoneGenerator samples(m, {.margin = rig.sc.robot->safety_margin});
  JointConfigurations q;
  q.resize(3, dof);
  std::copy(in.q_now.begin(), in.q_now.end(), q[0].begin());
  std::copy(in.lookahead.begin(), in.lookahead.end(), q[1].begin());
  SafetyZones zones;
  samples.generate(q, rig.sc.robot->X_WB, zones);
  const ConvexPolytope pole_box = ConvexPolytope::box(Pose::translation(pole), {0.06, 0.06, 1.6});
  for (int z = 0; z < zones.size(); ++z)
    EXPECT_GT(distance(zones.zones[z], pole_box).distance, 0.08) << "zone " << z;
  std::vector<double> mid(dof);
  for (int j = 0; j < dof; ++j) mid[j] = 0.5 * (q[1][j] + q[2][j]);
  const auto X = m.link_poses(mid, rig.sc.robot->X_WB);
  const int wrist = m.geometry_links().back();
  ConvexPolytope link = m.link(wrist).hull;
  link.transform(X[wrist]);
  EXPECT_EQ(distance(link, pole_box).distance, 0) << "the wrist passes through the pole";

  const CycleReport& swept = rig.engine.process(in);
  EXPECT_TRUE(swept.collision) << swept.reason_text;
  EXPECT_EQ(swept.collision_config, 2) << swept.reason_text;  // the motion from sample 1 to 2
  // The old behaviour, zones at the samples only: the pole is missed.
  EngineConfig config = rig.sc.engine;
  config.swept_zones = false;
  Engine sampled(config);
  const CycleReport& r = sampled.process(in);
  EXPECT_FALSE(r.collision) << r.reason_text;
  EXPECT_GT(r.min_distance, 0.02);
}

TEST(Engine, TheRobotStaysInsideTheSurveilledSpaceInBothScenarios) {
  for (const char* file : {"scenarios/paper_cell.yaml", "scenarios/eight_sensors.yaml"}) {
    const Scenario sc = load_scenario(testing::source_path(file));
    const SurveilledSpace space(sc.cell.sensors, sc.cell.clip_box);
    SafetyZoneGenerator hulls(*sc.robot->model, {.margin = 0});
    JointConfigurations q;
    q.resize(1, sc.robot->model->dof());
    SafetyZones z;
    double worst = -INFINITY;
    for (double t = 0; t < sc.robot->trajectory.end_time(); t += 0.05) {
      sc.robot->trajectory.sample(t, q[0]);
      hulls.generate(q, sc.robot->X_WB, z);
      for (int i = 0; i < z.size(); ++i)
        for (const Vec3& v : z.zones[i].vertices()) worst = std::max(worst, space.polytope().max_plane_distance(v));
    }
    EXPECT_LT(worst, -0.05) << file << ": a moving link comes within 5 cm of leaving S";
  }
}

}  // namespace
}  // namespace cellwatch
