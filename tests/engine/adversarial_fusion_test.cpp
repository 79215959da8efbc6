// Fusion's work bound against adversarial frames: every sensor's image shattered into hundreds of
// segments (salt-and-pepper depth: dropouts and returns far too near; a fence of thin poles), fused
// with a small clip budget. The bound must hold (counted clip operations, not time) and the result
// must stay conservative against the ground truth of the scene — also through the whole cycle with
// a robot, where fusion, fragment groups, the known space's tests and the distance stage share one
// budget (WorkBudget) and fall back conservatively where it cannot pay.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "engine/engine.h"
#include "engine/fusion.h"
#include "engine/sensor_stage.h"
#include "engine/voxel_occupancy.h"
#include "robot/model_library.h"
#include "sensors/surveilled_space.h"
#include "tests/engine/scene_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {


// A row of thin poles across the cell (each below the detection capability: it shatters the
// images behind it but is not itself guaranteed to be seen).
void add_fence(std::mt19937_64& rng, testing::RandomCell& cell) {
  std::uniform_real_distribution<double> u(0, 1);
  const Aabb& b = cell.clip_box;
  const Vec3 from{b.min.x + u(rng) * (b.max.x - b.min.x), b.min.y, 0};
  const Vec3 to{b.min.x + u(rng) * (b.max.x - b.min.x), b.max.y, 0};
  const double height = b.max.z - b.min.z;
  for (int k = 0; k < 24; ++k) {
    const Vec3 c = from + ((k + 0.5) / 24) * (to - from) + Vec3{0, 0, b.min.z + height / 2};
    cell.objects.push_back({Shape::cylinder(0.004, height), Pose::translation(c)});
  }
}

// Salt and pepper, both conservative: a dropout occupies its whole ray, a return nearer than the
// surface occupies more of it.
void shatter(std::mt19937_64& rng, std::vector<DepthImage>& depth, double rate) {
  std::uniform_real_distribution<double> u(0, 1);
  for (DepthImage& d : depth)
    for (float& z : d.pixels) {
      const double x = u(rng);
      if (x < rate / 2) z = NAN;
      else if (x < rate && std::isfinite(z)) z = static_cast<float>(z * (0.3 + 0.65 * u(rng)));
    }
}

TEST(AdversarialFusion, ShatteredImagesKeepTheClipBudgetAndStayConservative) {
  auto rng = testing::test_rng();
  std::uniform_real_distribution<double> u(0, 1);
  SensorStage::Config config;
  config.noise_margin = 0;  // noise-free scene, but...
  config.speck_pixels = 0;  // ...every speck stays: hundreds of segments per sensor
  const int cases = testing::property_cases(20);
  int shattered = 0, with_covers = 0, scenes = 0;
  long checked = 0;
  for (int iter = 0; iter < cases; ++iter) {
    testing::RandomCell cell = testing::random_cell(rng, {.min_sensors = 2, .max_sensors = 5, .min_objects = 1,
                                                          .max_objects = 4, .min_width = 96, .max_width = 128});
    const size_t true_objects = cell.objects.size();
    if (u(rng) < 0.5) {
      add_fence(rng, cell);
      testing::render(cell);
    }
    shatter(rng, cell.depth, 0.05 + 0.1 * u(rng));
    SurveilledSpace space(cell.sensors, cell.clip_box);
    if (space.polytope().empty()) continue;
    ++scenes;
    std::vector<std::unique_ptr<SensorStage>> stages;
    std::vector<SensorStage::Output> outputs(cell.sensors.size());
    std::vector<std::span<const ShadowHull>> views;
    size_t fewest = SIZE_MAX;
    // Every other scene with the voxel layer (it prunes tuples and tightens the covers).
    const bool with_voxels = iter % 2 == 1;
    VoxelOccupancy grid({.voxel = 0.05});
    grid.reset(space.bounds(), static_cast<int>(cell.sensors.size()));
    for (size_t i = 0; i < cell.sensors.size(); ++i) {
      stages.push_back(std::make_unique<SensorStage>(cell.sensors[i], static_cast<int>(i), space.bounds(), config));
      ASSERT_EQ(stages[i]->run({cell.depth[i].pixels, {}, {}}, outputs[i]), SensorStage::Status::ok);
      views.push_back(outputs[i].hulls.items());
      fewest = std::min(fewest, outputs[i].hulls.size());
      grid.mark(static_cast<int>(i), views.back());
    }
    grid.combine();
    shattered += fewest >= 100;
    const int budget = 500 + static_cast<int>(3000 * u(rng));
    Fusion fusion({.max_clips = budget});
    ReusableList<FusedObject> fused;
    ASSERT_EQ(fusion.fuse(views, space.polytope(), fused, nullptr, Fusion::kAllLinks, with_voxels ? &grid : nullptr),
              Fusion::Status::ok);
    ASSERT_LE(fusion.stats().clips, budget) << "scene " << iter;
    ASSERT_LE(static_cast<int>(fused.size()), budget + 1) << "scene " << iter;
    with_covers += fusion.stats().covers > 0;

    // Ground truth: every sampled point of every true object (not the poles) inside S is covered.
    std::vector<Vec3> samples;
    for (size_t k = 0; k < true_objects; ++k) {
      if (testing::width_in_footprints(cell, cell.objects[k]) < testing::kDetectionCapability) continue;
      samples.clear();
      cell.objects[k].shape.sample_interior(rng, 100, samples);
      for (const Vec3& p_O : samples) {
        const Vec3 p = cell.objects[k].X_WO * p_O;
        if (!space.polytope().contains(p, -1e-6)) continue;
        ++checked;
        bool covered = false;
        for (const FusedObject& o : fused) covered = covered || o.polytope.contains(p, 1e-6);
        ASSERT_TRUE(covered) << "scene " << iter << ": object " << k << " point (" << p.x << ", " << p.y << ", "
                             << p.z << ") is in S but in no fused object (" << fused.size() << " fused, "
                             << fusion.stats().covers << " covers, budget " << budget << ")";
      }
    }
  }
  EXPECT_GT(scenes, cases / 2);
  EXPECT_GT(shattered, scenes / 2);    // the images were shattered...
  EXPECT_GT(with_covers, scenes / 2);  // ...so far that the budget ran out and covers were taken
  EXPECT_GT(checked, 20L * scenes);
}

// A shattered robot cell (speck removal off, so every speck stays a segment: hundreds per
// sensor) and its cycle with a given work budget.
struct ShatteredCycle {
  testing::RobotCell cell;
  std::unique_ptr<Engine> engine;
  const CycleReport* report = nullptr;
  ShatteredCycle(std::mt19937_64& rng, std::shared_ptr<const RobotModel> model) {
    std::uniform_real_distribution<double> u(0, 1);
    cell = testing::random_robot_cell(rng, std::move(model), 1 + static_cast<int>(rng() % 4));
    for (SensorStage::Config& s : cell.config.sensor_stages) s.speck_pixels = 0;
    shatter(rng, cell.depth, 0.05 + 0.1 * u(rng));
  }
  // The cycle with max_clips = budget and fusion's share of it (a fresh engine).
  const CycleReport& run(int budget, double later_share = Fusion::Config{}.later_share) {
    cell.config.fusion.max_clips = budget;
    cell.config.fusion.later_share = later_share;
    engine = std::make_unique<Engine>(cell.config);
    std::vector<SensorFrame> frames;
    for (const DepthImage& d : cell.depth) frames.push_back({d.pixels, 0.0});
    report = &engine->process({0.0, frames, cell.q, {}});
    return *report;
  }
};

// Ground truth of one cycle: every sampled true point in S lies in a fused object or in the space
// the known bodies explain (returns the points checked, -1 after a failure), and `truth` becomes
// the true distance from the zones to the objects that lie wholly in S, unexplained.
long check_against_truth(const ShatteredCycle& c, std::mt19937_64& rng, int iter, double& truth) {
  const Engine& engine = *c.engine;
  const CycleReport& r = *c.report;
  truth = INFINITY;
  long checked = 0;
  std::vector<Vec3> samples;
  for (const testing::TrueObject& o : c.cell.objects) {
    if (testing::width_in_footprints(engine.sensors(), o) < testing::kDetectionCapability) continue;
    samples.clear();
    o.shape.sample_interior(rng, 100, samples);
    bool whole = true;  // wholly in S and nowhere explained: its true distance counts
    for (const Vec3& p_O : samples) {
      const Vec3 p = o.X_WO * p_O;
      if (!engine.surveilled_space().contains(p, -1e-6)) {
        whole = false;
        continue;
      }
      ++checked;
      const bool explained = engine.explained(p);
      whole = whole && !explained;
      bool covered = explained;
      for (const FusedObject& f : r.fused_objects) covered = covered || f.polytope.contains(p, 1e-6);
      if (!covered) {
        ADD_FAILURE() << "scene " << iter << ": point (" << p.x << ", " << p.y << ", " << p.z
                      << ") is in S, in no fused object and not explained";
        return -1;
      }
    }
    if (whole)
      for (const ConvexPolytope& zone : r.safety_zones) truth = std::min(truth, testing::true_distance(zone, o));
  }
  return checked;
}

TEST(AdversarialFusion, ShatteredImagesAroundARobotKeepTheBudgetThroughTheCycle) {
  // The whole cycle (robot split, known space, fusion with its containment tests, fragment groups,
  // collision check) on shattered images of a robot cell with a small budget: fusion's clip count,
  // containment tests included, stays within max_clips, the cycle never fails for work, and every
  // true point in S lies in a fused object or in the space the known bodies explain.
  auto model = std::make_shared<const RobotModel>(load_builtin_robot("rx130"));
  const int cases = testing::property_cases(20);
  int with_covers = 0, tested = 0;
  long checked = 0;
  for (int iter = 0; iter < cases; ++iter) {
    auto rng = testing::case_rng(iter);
    std::uniform_real_distribution<double> u(0, 1);
    const int budget = 300 + static_cast<int>(2000 * u(rng));
    ShatteredCycle c(rng, model);
    const CycleReport& r = c.run(budget);
    ASSERT_TRUE(r.safe || r.reason == UnsafeReason::collision) << "scene " << iter << ": " << r.reason_text;
    ASSERT_LE(r.fusion_clips, budget) << "scene " << iter;
    ASSERT_LE(r.fused, budget + 1) << "scene " << iter;
    with_covers += r.fusion_covers > 0;
    tested += r.robot_pieces + r.fusion_body_boxed > 0;
    double truth;
    const long n = check_against_truth(c, rng, iter, truth);
    ASSERT_GE(n, 0);
    checked += n;
  }
  EXPECT_GT(with_covers, cases / 4);  // the budget ran out...
  EXPECT_GT(tested, cases / 2);       // ...with the robot recognised (explained pieces dropped)
  EXPECT_GT(checked, 0L);
}

TEST(AdversarialFusion, ShatteredImagesKeepTheCycleBudgetWithSafeFallbacks) {
  // The cycle's one budget (max_clips: fusion, fragment groups, the known space's tests and the
  // distance stage together). Each shattered cell runs with an ample budget (the reference), then
  // either starved as a whole, or with fusion given exactly what it needed and the stages after it
  // less than they needed (Fusion::Config::later_share 0). Every run: the count of geometric
  // operations never exceeds the budget, the cycle is never unsafe for work (only collisions,
  // which a fallback may add), and every true point is covered or explained. Against the
  // reference: a collision stays one (at the same or an earlier configuration), a distance never
  // grows; and a safe cycle's distance is never above the true one.
  auto model = std::make_shared<const RobotModel>(load_builtin_robot("rx130"));
  const int cases = testing::property_cases(6);
  int starved = 0, later_fallbacks = 0, compared = 0, against_reference = 0;
  long checked = 0;
  for (int iter = 0; iter < cases; ++iter) {
    auto rng = testing::case_rng(1000 + iter);
    std::uniform_real_distribution<double> u(0, 1);
    ShatteredCycle c(rng, model);
    const CycleReport& ample = c.run(1 << 24);
    ASSERT_EQ(ample.fallbacks.total(), 0) << "scene " << iter;
    const bool ref_collision = ample.collision;
    const int ref_config = ample.collision_config, fusion_needed = ample.fusion_clips, needed = ample.work_spent;
    const double ref_distance = ample.min_distance;
    const bool whole = iter % 3 == 0;  // a third starved as a whole, the rest after fusion
    const int budget = whole ? 20 + static_cast<int>(200 * u(rng))
                             : std::max(1, fusion_needed + static_cast<int>(u(rng) * (needed - fusion_needed)));
    const CycleReport& r = c.run(budget, whole ? Fusion::Config{}.later_share : 0.0);
    ASSERT_TRUE(r.safe || r.reason == UnsafeReason::collision) << "scene " << iter << ": " << r.reason_text;
    ASSERT_LE(r.work_spent, budget) << "scene " << iter;
    ASSERT_LE(r.fusion_clips, r.work_spent) << "scene " << iter;
    EXPECT_EQ(r.fallbacks.covers, r.fusion_covers) << "scene " << iter;
    if (!whole) {
      EXPECT_EQ(r.fusion_clips, fusion_needed) << "scene " << iter;  // fusion exact
    }
    starved += r.fallbacks.total() > 0;
    later_fallbacks += r.fallbacks.groups + r.fallbacks.tests + r.fallbacks.pairs > 0;
    if (ref_collision) {
      ASSERT_TRUE(r.collision) << "scene " << iter;
      EXPECT_LE(r.collision_config, ref_config) << "scene " << iter;
    } else if (!r.collision) {
      ++against_reference;
      EXPECT_LE(r.min_distance, ref_distance + 1e-9) << "scene " << iter;
    }
    double truth;
    const long n = check_against_truth(c, rng, iter, truth);
    ASSERT_GE(n, 0);
    checked += n;
    if (r.safe && std::isfinite(truth)) {
      ++compared;
      EXPECT_LE(r.min_distance, truth + 1e-6) << "scene " << iter << ": budget " << budget;
    }
  }
  EXPECT_GT(starved, cases / 2);        // fallbacks were taken...
  EXPECT_GT(later_fallbacks, cases / 4);  // ...also after fusion
  EXPECT_GT(checked, 0L);
  std::printf("%d scenes, %d with fallbacks (%d after fusion); distances compared with the ample budget's in %d, "
              "with the truth in %d\n",
              cases, starved, later_fallbacks, against_reference, compared);
}

}  // namespace
}  // namespace cellwatch
