// Ground truth: the fused obstacle set contains every point of every real object inside S, and the
// distance it reports to a zone never exceeds the true one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

#include "engine/collision_check.h"
#include "engine/engine.h"
#include "engine/fusion.h"
#include "engine/sensor_stage.h"
#include "robot/model_library.h"
#include "sensors/surveilled_space.h"
#include "tests/engine/scene_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

// Objects are guaranteed to be seen when at least this many pixel footprints wide in every sensor
// (centre-ray sampling with footprint dilation and the slope margin).
constexpr double kDetectionCapability = 3.0;

struct Fused {
  SurveilledSpace space;
  ReusableList<FusedObject> objects;
  std::vector<std::unique_ptr<SensorStage>> stages;
  std::vector<SensorStage::Output> outputs;
};

// Random cells for sensors watched in k x k blocks: k times the usual resolution, so that the
// pooled images have the usual one.
testing::RandomCellOptions cell_options(int k) {
  if (k == 1) return {};
  return {.min_width = 96 * k, .max_width = 160 * k, .pixel_multiple = k};
}

// The cell's sensors as stages with this pool watch them.
std::vector<Sensor> watched_sensors(const testing::RandomCell& cell, int pool) {
  std::vector<Sensor> watched;
  for (const Sensor& sensor : cell.sensors) watched.push_back(sensor.pooled(pool));
  return watched;
}

// `watched`: the sensors as the stages watch them (cell.sensors pooled by config.pool).
void fuse_cell(const testing::RandomCell& cell, std::span<const Sensor> watched, const SensorStage::Config& config,
               Fused& out) {
  std::vector<std::span<const ShadowHull>> views;
  out.outputs.resize(cell.sensors.size());
  for (size_t i = 0; i < cell.sensors.size(); ++i) {
    out.stages.push_back(std::make_unique<SensorStage>(watched[i], static_cast<int>(i), out.space.bounds(), config));
    ASSERT_EQ(out.stages[i]->run({cell.depth[i].pixels, {}, {}}, out.outputs[i]), SensorStage::Status::ok);
    views.push_back(out.outputs[i].hulls.items());
  }
  Fusion fusion({});
  ASSERT_EQ(fusion.fuse(views, out.space.polytope(), out.objects), Fusion::Status::ok);
}

// Which sensor's hulls miss p, and what that sensor's pixel there saw.
std::string explain_miss(const testing::RandomCell& cell, const Fused& f, const Vec3& p) {
  std::string why;
  for (size_t i = 0; i < cell.sensors.size(); ++i) {
    double best = INFINITY;
    for (const ShadowHull& h : f.outputs[i].hulls) best = std::min(best, h.polytope.max_plane_distance(p));
    if (best <= 1e-6) continue;
    double u, v, depth;
    cell.sensors[i].project(p, u, v, depth);
    const int pu = static_cast<int>(std::lround(u)), pv = static_cast<int>(std::lround(v));
    char line[400];
    if (f.stages[i]->pool() > 1) {
      std::snprintf(line, sizeof line, "\n  sensor %zu: %g m outside its %zu hulls (pooled %d); pixel (%g, %g) point depth %g",
                    i, best, f.outputs[i].hulls.size(), f.stages[i]->pool(), u, v, depth);
    } else if (!cell.depth[i].contains(pu, pv)) {
      std::snprintf(line, sizeof line, "\n  sensor %zu: outside its image (%g, %g)", i, u, v);
    } else {
      const size_t k = cell.depth[i].index(pu, pv);
      std::snprintf(line, sizeof line,
                    "\n  sensor %zu: %g m outside its %zu hulls; pixel (%g, %g) point depth %g, measured %g, "
                    "near %g, class %d, label %d",
                    i, best, f.outputs[i].hulls.size(), u, v, depth, cell.depth[i].pixels[k],
                    f.stages[i]->near_depth()[k], f.stages[i]->intervals().cls[k], f.stages[i]->labels()[k]);
    }
    why += line;
    if (std::getenv("CELLWATCH_DEBUG_PATCH") && cell.depth[i].contains(pu, pv)) {
      for (int y = pv - 3; y <= pv + 3; ++y) {
        why += "\n    ";
        for (int x = pu - 3; x <= pu + 3; ++x) {
          if (!cell.depth[i].contains(x, y)) continue;
          std::snprintf(line, sizeof line, "%7.3f/%-6.3g", cell.depth[i].at(x, y),
                        f.stages[i]->near_depth()[cell.depth[i].index(x, y)]);
          why += line;
        }
      }
    }
  }
  return why.empty() ? "\n  every sensor covers it: the fusion lost it" : why;
}

// Depth noise of a test: sigma + sigma_per_m x depth, margins of noise_sigmas sigma.
struct TestNoise {
  double sigma = 0, sigma_per_m = 0, noise_sigmas = 0;
  bool on() const { return sigma > 0 || sigma_per_m > 0; }
  // With noise the guarantee is statistical: at most this share of the true points may lie outside
  // every fused object — the chance that one reading errs past its margin (a point is missed only
  // where its sensor's readings around it all err that far).
  double bound() const { return on() ? testing::normal_tail(noise_sigmas) : 0.0; }
};

// Noise-free (the default), every true point in S lies in a fused object; with noise at most
// noise.bound() of them may not.
// `dropouts`: the share of pixels whose reading is then lost (NaN), at random: noise-free, the
// guarantee stays exact (a lost reading only occupies more, or is a speck below the capability).
void expect_every_true_point_covered(const SensorStage::Config& config, double capability, int cases,
                                     const TestNoise& noise = {}, double dropouts = 0) {
  long checked = 0, missed = 0;
  int scenes = 0, too_small = 0, selected = 0;
  for (int iter = 0; iter < cases; ++iter) {
    if (!testing::property_case_selected(iter)) continue;
    ++selected;
    auto rng = testing::case_rng(iter);
    testing::RandomCell cell = testing::random_cell(rng, cell_options(config.pool));
    const std::vector<Sensor> watched = watched_sensors(cell, config.pool);
    Fused fused{SurveilledSpace(watched, cell.clip_box), {}, {}, {}};
    if (fused.space.polytope().empty()) continue;
    ++scenes;
    if (noise.on()) testing::add_noise(cell.depth, cell.sensors, noise.sigma, noise.sigma_per_m, rng());
    if (dropouts > 0) {
      std::bernoulli_distribution lost(dropouts);
      for (DepthImage& d : cell.depth)
        for (float& x : d.pixels)
          if (lost(rng)) x = std::numeric_limits<float>::quiet_NaN();
    }
    fuse_cell(cell, watched, config, fused);
    std::vector<Vec3> samples;
    for (size_t k = 0; k < cell.objects.size(); ++k) {
      // Objects narrower than the detection capability can slip between pixel-centre rays.
      if (testing::width_in_footprints(watched, cell.objects[k]) < capability) {
        ++too_small;
        continue;
      }
      samples.clear();
      cell.objects[k].shape.sample_interior(rng, 200, samples);
      for (const Vec3& p_O : samples) {
        const Vec3 p = cell.objects[k].X_WO * p_O;
        if (!fused.space.polytope().contains(p, -1e-6)) continue;  // strictly inside S
        ++checked;
        bool covered = false;
        for (const FusedObject& o : fused.objects) covered = covered || o.polytope.contains(p, 1e-6);
        if (noise.on()) {
          missed += !covered;
          continue;
        }
        ASSERT_TRUE(covered) << testing::case_label(iter) << ": object " << k << " (" << to_string(cell.objects[k].shape.type)
                             << ") point (" << p.x << ", " << p.y << ", " << p.z << ") is in S but in no fused object ("
                             << fused.objects.size() << " fused, " << cell.sensors.size() << " sensors)"
                             << explain_miss(cell, fused, p);
      }
    }
  }
  EXPECT_GT(scenes, selected / 2);
  EXPECT_GT(checked, 100 * selected);
  EXPECT_LE(static_cast<double>(missed), noise.bound() * static_cast<double>(checked))
      << missed << " of " << checked << " true points in S lie outside every fused object";
  std::printf("seed %llu: %d scenes, %ld true points in S checked, %d objects below the detection capability",
              static_cast<unsigned long long>(testing::property_seed()), scenes, checked, too_small);
  if (noise.on())
    std::printf("; noise %g + %g/m, margins %g sigma: %ld outside every fused object (rate %.3g, bound %.3g)", noise.sigma,
                noise.sigma_per_m, noise.noise_sigmas, missed, static_cast<double>(missed) / std::max(checked, 1L),
                noise.bound());
  std::printf("\n");
}

TEST(Conservativeness, EveryTruePointInsideSIsInsideSomeFusedObject) {
  SensorStage::Config config;  // defaults: footprint dilation, slope margin, speck removal
  config.noise_margin = 0;     // noise-free images
  expect_every_true_point_covered(config, kDetectionCapability, testing::property_cases(10000));
}

TEST(Conservativeness, WithoutSpeckRemovalToo) {
  SensorStage::Config config;
  config.noise_margin = 0;
  config.speck_pixels = 0;
  expect_every_true_point_covered(config, kDetectionCapability, testing::property_cases(3000));
}

TEST(Conservativeness, WithTheFlyingPixelFilterToo) {
  // Noise-free images hold no mixed pixels, but steep surfaces seen at a grazing angle lie
  // between their neighbours too: the filter must leave what footprint dilation needs of them.
  SensorStage::Config config;
  config.noise_margin = 0;
  config.reject_flying_pixels = true;
  expect_every_true_point_covered(config, kDetectionCapability, testing::property_cases(1000));
}

TEST(Conservativeness, WithPooledSensorsTheCapabilityCountsBlocks) {
  // Sensors watched in 2x2 and 4x4 blocks (SensorStage::Config::pool), the flying-pixel filter at
  // the cameras' resolution before pooling, 1 % of the readings lost (isolated ones are left out
  // of their blocks, as speck removal would remove them): every true point of an object 3 blocks
  // wide in every sensor lies in a fused object. (Not with the mean: noise-free and without a noise margin its
  // blend of neighbours moves near edges away at full resolution too.)
  for (const int k : {2, 4}) {
    SCOPED_TRACE("pool " + std::to_string(k));
    SensorStage::Config config;
    config.noise_margin = 0;
    config.reject_flying_pixels = true;
    config.pool = k;
    expect_every_true_point_covered(config, kDetectionCapability, testing::property_cases(k == 2 ? 300 : 100), {}, 0.01);
  }
}

TEST(Conservativeness, WithNoiseTheMissRateStaysInsideTheStatisticalBound) {
  // Gaussian depth noise (a good time-of-flight camera's: 5 mm + 3 mm/m) with 3-sigma margins, no
  // mean filter: at most normal_tail(3) = 0.135 % of the true points in S may be missed.
  const TestNoise noise{0.005, 0.003, 3};
  SensorStage::Config config;
  config.noise_margin = static_cast<float>(noise.noise_sigmas * noise.sigma);
  config.noise_margin_per_m = static_cast<float>(noise.noise_sigmas * noise.sigma_per_m);
  config.known_margin_per_m = config.noise_margin_per_m;
  expect_every_true_point_covered(config, kDetectionCapability, testing::property_cases(40), noise);
}

TEST(Conservativeness, ReportedDistanceNeverExceedsTheTrueDistance) {
  SensorStage::Config config;
  config.noise_margin = 0;
  std::uniform_real_distribution<double> u(0, 1);
  int compared = 0, selected = 0;
  const int cases = testing::property_cases(10000);
  for (int iter = 0; iter < cases; ++iter) {
    if (!testing::property_case_selected(iter)) continue;
    ++selected;
    auto rng = testing::case_rng(iter);
    testing::RandomCell cell = testing::random_cell(rng);
    Fused fused{SurveilledSpace(cell.sensors, cell.clip_box), {}, {}, {}};
    if (fused.space.polytope().empty()) continue;
    fuse_cell(cell, cell.sensors, config, fused);
    // Random box zones inside S's bounds; the true distance to every object that lies in S.
    std::vector<ConvexPolytope> zones;
    std::vector<ZoneSource> sources;
    const Aabb b = fused.space.bounds();
    for (int z = 0; z < 4; ++z) {
      const Vec3 c{b.min.x + u(rng) * (b.max.x - b.min.x), b.min.y + u(rng) * (b.max.y - b.min.y),
                   b.min.z + u(rng) * (b.max.z - b.min.z)};
      zones.push_back(ConvexPolytope::box(Pose::from_rpy(c, {u(rng), u(rng), u(rng)}), {0.2, 0.3, 0.4}));
      sources.push_back({0, z});
    }
    CollisionCheck check;
    KnownSpace nothing;
    const auto& r = check.check(zones, sources, fused.objects.items(), nothing);
    ASSERT_TRUE(r.ok);
    double truth = INFINITY;
    for (const auto& o : cell.objects) {
      // Only objects wholly inside S and within the detection capability are guaranteed to be seen.
      if (testing::width_in_footprints(cell, o) < kDetectionCapability) continue;
      std::vector<Vec3> s;
      o.shape.sample_interior(rng, 100, s);
      bool inside = true;
      for (const Vec3& p : s) inside = inside && fused.space.polytope().contains(o.X_WO * p, -1e-3);
      if (!inside) continue;
      for (const auto& zone : zones) truth = std::min(truth, testing::true_distance(zone, o));
    }
    if (!std::isfinite(truth)) continue;
    ++compared;
    EXPECT_LE(r.min_distance, truth + 1e-6) << testing::case_label(iter);
  }
  EXPECT_GT(compared, selected / 100);
  std::printf("seed %llu: %d scenes, %d with a true distance compared\n",
              static_cast<unsigned long long>(testing::property_seed()), selected, compared);
}

// The known-space path: objects near a robot at a random configuration (2 to 4 cameras). Every
// true point in S lies in a fused object, or in the space the known bodies explain (hidden from
// every sensor by the robot and within known_extent of it) — nowhere else may a removal step
// (speck removal, holes joining the robot, the robot split) lose it; with noise, at most
// noise.bound() of the points.
void expect_robot_cells_covered(int cases_per_model, const TestNoise& noise = {}) {
  long checked = 0, explained = 0, missed = 0;
  int scenes = 0, too_small = 0;
  for (const char* name : {"rx130", "ur10e"}) {
    auto model = std::make_shared<const RobotModel>(load_builtin_robot(name));
    for (int iter = 0; iter < cases_per_model; ++iter) {
      if (!testing::property_case_selected(iter)) continue;
      auto rng = testing::case_rng(iter);
      testing::RobotCell cell = testing::random_robot_cell(rng, model, 1 + static_cast<int>(rng() % 4));
      if (noise.on()) testing::add_noise(cell, noise.sigma, noise.sigma_per_m, noise.noise_sigmas, rng());
      Engine engine(cell.config);
      std::vector<SensorFrame> frames;
      for (const DepthImage& d : cell.depth) frames.push_back({d.pixels, 0.0});
      const CycleReport& r = engine.process({0.0, frames, cell.q, {}});
      ASSERT_NE(r.reason, UnsafeReason::hull_failed);
      ++scenes;
      std::vector<Vec3> samples;
      for (size_t k = 0; k < cell.objects.size(); ++k) {
        const testing::TrueObject& o = cell.objects[k];
        double width = INFINITY;
        for (const Sensor& s : engine.sensors()) {
          double u, v, depth;
          if (!s.project(o.X_WO.t, u, v, depth)) continue;
          const double w = o.shape.type == ShapeType::box ? std::min({o.shape.size.x, o.shape.size.y, o.shape.size.z})
                                                          : 2 * o.shape.radius;
          width = std::min(width, w / (depth / std::min(s.intrinsics().fx, s.intrinsics().fy)));
        }
        if (width < kDetectionCapability) {
          ++too_small;
          continue;
        }
        samples.clear();
        o.shape.sample_interior(rng, 200, samples);
        for (const Vec3& p_O : samples) {
          const Vec3 p = o.X_WO * p_O;
          if (!engine.surveilled_space().contains(p, -1e-6)) continue;
          ++checked;
          bool covered = engine.explained(p);
          explained += covered;
          for (const FusedObject& f : r.fused_objects) covered = covered || f.polytope.contains(p, 1e-6);
          if (noise.on()) {
            missed += !covered;
            continue;
          }
          if (!covered && std::getenv("DBG")) {
            for (size_t i = 0; i < engine.sensors().size(); ++i) {
              const Sensor& sen = engine.sensors()[i];
              double u, v, depth;
              sen.project(p, u, v, depth);
              const int pu = static_cast<int>(std::lround(u)), pv = static_cast<int>(std::lround(v));
              const size_t px = static_cast<size_t>(pv) * sen.width() + pu;
              int in = 0, kin = 0;
              for (const ShadowHull& h : engine.hulls(static_cast<int>(i))) in += h.polytope.contains(p, 1e-6);
              for (const ShadowHull& h : engine.known_hulls(static_cast<int>(i))) kin += h.polytope.contains(p, 1e-6);
              std::printf("sensor %zu: pixel (%.2f, %.2f) depth %.3f measured %.3f near %.3f label %d; in %d hulls, %d known hulls; specks %d\n", i, u, v, depth,
                          cell.depth[i].pixels[px], engine.near_depth(static_cast<int>(i))[px], engine.labels(static_cast<int>(i))[px], in, kin, r.speck_pixels[i]);
              for (int y = pv - 3; y <= pv + 3; ++y) {
                std::printf("   ");
                for (int x = pu - 3; x <= pu + 3; ++x) {
                  const size_t q = static_cast<size_t>(y) * sen.width() + x;
                  std::printf(" %6.3f/%6.3f/%3d", cell.depth[i].pixels[q], engine.near_depth(static_cast<int>(i))[q], engine.labels(static_cast<int>(i))[q]);
                }
                std::printf("\n");
              }
            }
          }
          ASSERT_TRUE(covered) << name << " " << testing::case_label(iter) << ": object " << k << " ("
                               << to_string(o.shape.type) << ") point (" << p.x << ", " << p.y << ", " << p.z
                               << ") is in S but neither in a fused object (" << r.fused_objects.size()
                               << ") nor explained by the robot";
        }
      }
    }
  }
  EXPECT_GT(checked, 20 * scenes);
  EXPECT_LE(static_cast<double>(missed), noise.bound() * static_cast<double>(checked))
      << missed << " of " << checked << " true points in S are neither in a fused object nor explained";
  std::printf("seed %llu: %d robot cells, %ld true points in S checked (%ld explained by the robot), %d objects "
              "below the detection capability",
              static_cast<unsigned long long>(testing::property_seed()), scenes, checked, explained, too_small);
  if (noise.on())
    std::printf("; noise %g + %g/m, margins %g sigma: %ld neither covered nor explained (rate %.3g, bound %.3g)",
                noise.sigma, noise.sigma_per_m, noise.noise_sigmas, missed,
                static_cast<double>(missed) / std::max(checked, 1L), noise.bound());
  std::printf("\n");
}

TEST(Conservativeness, WithARobotInTheCellEveryTruePointIsAnObstacleOrExplained) {
  expect_robot_cells_covered(testing::property_cases(500));  // noise-free
}

TEST(Conservativeness, WithARobotAndNoiseTheMissRateStaysInsideTheStatisticalBound) {
  // The robot cells with Gaussian depth noise (4 mm + 3 mm/m) and the margins derived from it:
  // 3 sigma noise margin, known margin 3 sigma more and 1 cm (README "What is guaranteed").
  expect_robot_cells_covered(testing::property_cases(10), TestNoise{0.004, 0.003, 3});
}

}  // namespace
}  // namespace cellwatch
