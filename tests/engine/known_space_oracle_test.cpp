// The known space on real robots against an oracle of its definition (issue 13 item 8): every
// builtin robot at random configurations, 2 to 4 cameras around it, Gaussian depth noise with its
// margins on. The oracle is K ∩ N point by point, written apart from KnownSpace: a point lies in
// one of every sensor's virtual hulls (the engine's known hulls of the cycle) and in one of the
// known bodies' boxes grown by known_extent (a link's hull box in its frame, at the cycle's joint
// values). KnownSpace never decides anything point by point in fusion: it decides containment of
// polytopes in a union of convex sets by decomposition, which is what is tested here.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/known_space.h"
#include "robot/model_library.h"
#include "tests/engine/scene_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

class KnownOracle {
 public:
  KnownOracle(const Engine& engine, const RobotModel& model, std::span<const double> q, const Pose& X_WB,
              double known_extent)
      : extent_(known_extent) {
    for (int i = 0; i < static_cast<int>(engine.sensors().size()); ++i) views_.push_back(engine.known_hulls(i));
    const std::vector<Pose> X_WL = model.link_poses(q, X_WB);
    for (int l = 0; l < model.link_count(); ++l) {
      if (!model.link(l).has_geometry()) continue;
      X_LW_.push_back(X_WL[l].inverse());
      boxes_.push_back(model.link(l).hull.bounds());
    }
  }
  std::span<const std::span<const ShadowHull>> views() const { return views_; }

  // p ∈ K ∩ N, every test loosened by `tolerance` metres (negative: tightened).
  bool known(const Vec3& p, double tolerance) const {
    if (views_.empty()) return false;
    bool near = false;
    for (size_t b = 0; b < boxes_.size() && !near; ++b) {
      const Vec3 q = X_LW_[b] * p;
      const double slack = extent_ + tolerance;
      near = q.x >= boxes_[b].min.x - slack && q.x <= boxes_[b].max.x + slack && q.y >= boxes_[b].min.y - slack &&
             q.y <= boxes_[b].max.y + slack && q.z >= boxes_[b].min.z - slack && q.z <= boxes_[b].max.z + slack;
    }
    if (!near) return false;
    for (const std::span<const ShadowHull>& view : views_) {
      bool in = false;
      for (size_t h = 0; h < view.size() && !in; ++h) in = inside(view[h].polytope, p, tolerance);
      if (!in) return false;
    }
    return true;
  }

 private:
  static bool inside(const ConvexPolytope& c, const Vec3& p, double tolerance) {
    if (c.empty()) return false;
    for (const Plane& plane : c.planes())
      if (dot(plane.normal, p) - plane.offset > tolerance) return false;
    return true;
  }

  double extent_;
  std::vector<std::span<const ShadowHull>> views_;
  std::vector<Pose> X_LW_;
  std::vector<Aabb> boxes_;
};

// KnownSpace's tolerance is 1e-6 per containment test; a decomposition nests a few of them.
constexpr double kLoose = 1e-5;

TEST(KnownSpace, OnNoisyRobotCellsNothingOutsideTheOracleIsExplained) {
  // Safety: a polytope explained whole (fusion drops it; a fused object flagged robot_piece is
  // no obstacle) holds no point the oracle leaves unknown, and unexplained() leaves no unknown
  // point of a polytope outside its pieces. Tightness, exactly as claimed (containment is decided
  // exactly): within its difference budget no piece holds a point the oracle finds known, and a
  // polytope not explained leaves at least one piece.
  long checked = 0, whole_points = 0, piece_points = 0, robot_piece_points = 0;
  int cells = 0, queries = 0, explained = 0, partly = 0, exhausted = 0;
  // Case k takes builtin robot k mod their count (each engine cycle is the cost of a case).
  std::vector<std::shared_ptr<const RobotModel>> models;
  for (const std::string& name : builtin_robot_names())
    models.push_back(std::make_shared<const RobotModel>(load_builtin_robot(name)));
  {
    const int cases = testing::property_cases(16);
    for (int iter = 0; iter < cases; ++iter) {
      if (!testing::property_case_selected(iter)) continue;
      const std::shared_ptr<const RobotModel>& model = models[static_cast<size_t>(iter) % models.size()];
      const std::string& name = model->name();
      auto rng = testing::case_rng(iter);
      testing::RobotCell cell = testing::random_robot_cell(rng, model, static_cast<int>(rng() % 3));
      testing::add_noise(cell, 0.004, 0.003, 3, rng());
      Engine engine(cell.config);
      std::vector<SensorFrame> frames;
      for (const DepthImage& d : cell.depth) frames.push_back({d.pixels, 0.0});
      const CycleReport& r = engine.process({0.0, frames, cell.q, {}});
      ASSERT_NE(r.reason, UnsafeReason::hull_failed) << name << " " << testing::case_label(iter);
      ++cells;
      const KnownOracle oracle(engine, *model, cell.q, cell.config.X_WB, cell.config.known_extent);
      const std::string where = name + " " + testing::case_label(iter);

      // The engine's own verdicts: robot pieces and explained points.
      for (size_t j = 0; j < r.fused_objects.size(); ++j) {
        if (j >= r.robot_piece.size() || !r.robot_piece[j]) continue;
        for (int k = 0; k < 50; ++k) {
          const Vec3 x = testing::random_point_in(rng, r.fused_objects[j].polytope, 3);
          ++robot_piece_points;
          ASSERT_TRUE(oracle.known(x, kLoose)) << where << ": robot piece " << j << " holds an unknown point";
        }
      }

      // Queries: the cycle's fused objects and random boxes near random links.
      std::vector<ConvexPolytope> bodies, tests;
      const std::vector<Pose> X_WL = model->link_poses(cell.q, cell.config.X_WB);
      std::vector<Aabb> links;
      for (int l = 0; l < model->link_count(); ++l) {
        if (!model->link(l).has_geometry()) continue;
        bodies.push_back(ConvexPolytope::box(model->link(l).hull.bounds().inflated(cell.config.known_extent)));
        bodies.back().transform(X_WL[l]);
        ConvexPolytope hull = model->link(l).hull;
        hull.transform(X_WL[l]);
        links.push_back(hull.bounds());
      }
      for (const FusedObject& f : r.fused_objects) tests.push_back(f.polytope);
      std::uniform_real_distribution<double> u(0, 1);
      for (int k = 0; k < 4; ++k) {
        const Aabb near = links[static_cast<size_t>(rng() % links.size())].inflated(0.2);
        const Vec3 c{near.min.x + u(rng) * (near.max.x - near.min.x), near.min.y + u(rng) * (near.max.y - near.min.y),
                     near.min.z + u(rng) * (near.max.z - near.min.z)};
        tests.push_back(ConvexPolytope::box(Pose::from_rpy(c, {6.283 * u(rng), 6.283 * u(rng), 6.283 * u(rng)}),
                                            {0.02 + 0.3 * u(rng), 0.02 + 0.3 * u(rng), 0.02 + 0.3 * u(rng)}));
      }
      KnownSpace known(KnownSpace::Config{.tolerance = cell.config.known_tolerance});
      known.set(oracle.views(), bodies);
      ReusableList<ConvexPolytope> rest;
      for (const ConvexPolytope& p : tests) {
        if (p.empty()) continue;
        ++queries;
        const bool whole = known.explains(p);
        const bool whole_exhausted = known.last_exhausted();
        rest.clear();
        known.unexplained(p, rest);
        const bool rest_exhausted = known.last_exhausted();
        exhausted += whole_exhausted || rest_exhausted;
        explained += whole;
        partly += !whole && !rest.empty();
        if (whole) {
          EXPECT_TRUE(rest.empty()) << where << ": explained, but " << rest.size() << " pieces left";
        } else if (!whole_exhausted && !rest_exhausted) {
          EXPECT_FALSE(rest.empty()) << where << ": not explained within the budget, yet no piece is left";
        }
        for (int k = 0; k < 100; ++k) {
          const Vec3 x = testing::random_point_in(rng, p, 3);  // near vertices, edges and faces too
          ++checked;
          if (whole) {
            ++whole_points;
            ASSERT_TRUE(oracle.known(x, kLoose)) << where << ": an explained polytope holds an unknown point";
          }
          if (oracle.known(x, 2 * cell.config.known_tolerance)) continue;
          bool in_rest = false;
          for (const ConvexPolytope& piece : rest) in_rest = in_rest || piece.contains(x, 1e-6);
          ASSERT_TRUE(in_rest) << where << ": an unknown point is in no unexplained piece";
        }
        if (rest_exhausted) continue;  // pieces appended whole: a superset, not tight
        for (const ConvexPolytope& piece : rest)
          for (int k = 0; k < 5; ++k) {
            const Vec3 x = testing::random_point_in(rng, piece, 1);
            ++piece_points;
            EXPECT_FALSE(oracle.known(x, 0)) << where << ": an unexplained piece holds a known point";
          }
      }
    }
  }
  EXPECT_GT(explained, 0);
  EXPECT_GT(partly, cells);
  EXPECT_GT(piece_points, 0);
  std::printf("seed %llu: %d noisy robot cells, %d queries (%d explained whole, %d partly, %d out of differences); "
              "%ld points checked (%ld in explained polytopes, %ld in robot pieces), %ld in unexplained pieces\n",
              static_cast<unsigned long long>(testing::property_seed()), cells, queries, explained, partly, exhausted,
              checked, whole_points, robot_piece_points, piece_points);
}

}  // namespace
}  // namespace cellwatch
