// Ground truth: the fused obstacle set contains every point of every real object inside S, and the
// distance it reports to a zone never exceeds the true one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/collision_check.h"
#include "engine/fusion.h"
#include "engine/sensor_stage.h"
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

void fuse_cell(const testing::RandomCell& cell, const SensorStage::Config& config, Fused& out) {
  std::vector<std::span<const ShadowHull>> views;
  out.outputs.resize(cell.sensors.size());
  for (size_t i = 0; i < cell.sensors.size(); ++i) {
    out.stages.push_back(std::make_unique<SensorStage>(cell.sensors[i], static_cast<int>(i), out.space.bounds(), config));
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
    if (!cell.depth[i].contains(pu, pv)) {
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

void expect_every_true_point_covered(const SensorStage::Config& config, double capability, int cases) {
  auto rng = testing::test_rng();
  long checked = 0;
  int scenes = 0, too_small = 0;
  for (int iter = 0; iter < cases; ++iter) {
    testing::RandomCell cell = testing::random_cell(rng);
    Fused fused{SurveilledSpace(cell.sensors, cell.clip_box), {}, {}, {}};
    if (fused.space.polytope().empty()) continue;
    ++scenes;
    fuse_cell(cell, config, fused);
    std::vector<Vec3> samples;
    for (size_t k = 0; k < cell.objects.size(); ++k) {
      // Objects narrower than the detection capability can slip between pixel-centre rays.
      if (testing::width_in_footprints(cell, cell.objects[k]) < capability) {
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
        ASSERT_TRUE(covered) << "scene " << iter << ": object " << k << " (" << to_string(cell.objects[k].shape.type)
                             << ") point (" << p.x << ", " << p.y << ", " << p.z << ") is in S but in no fused object ("
                             << fused.objects.size() << " fused, " << cell.sensors.size() << " sensors)"
                             << explain_miss(cell, fused, p);
      }
    }
  }
  EXPECT_GT(scenes, cases / 2);
  EXPECT_GT(checked, 100 * cases);
  std::printf("%d scenes, %ld true points in S checked, %d objects below the detection capability\n", scenes,
              checked, too_small);
}

TEST(Conservativeness, EveryTruePointInsideSIsInsideSomeFusedObject) {
  SensorStage::Config config;  // defaults: footprint dilation, slope margin, speck removal
  config.noise_margin = 0;     // noise-free images
  expect_every_true_point_covered(config, kDetectionCapability, testing::property_cases(1000));
}

TEST(Conservativeness, WithoutSpeckRemovalToo) {
  SensorStage::Config config;
  config.noise_margin = 0;
  config.speck_pixels = 0;
  expect_every_true_point_covered(config, kDetectionCapability, testing::property_cases(300));
}

TEST(Conservativeness, ReportedDistanceNeverExceedsTheTrueDistance) {
  auto rng = testing::test_rng();
  SensorStage::Config config;
  config.noise_margin = 0;
  std::uniform_real_distribution<double> u(0, 1);
  int compared = 0;
  for (int iter = 0; iter < testing::property_cases(300); ++iter) {
    testing::RandomCell cell = testing::random_cell(rng);
    Fused fused{SurveilledSpace(cell.sensors, cell.clip_box), {}, {}, {}};
    if (fused.space.polytope().empty()) continue;
    fuse_cell(cell, config, fused);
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
    EXPECT_LE(r.min_distance, truth + 1e-6) << "scene " << iter;
  }
  EXPECT_GT(compared, 10);
}

}  // namespace
}  // namespace cellwatch
