// The per-sensor stage against ground truth, built on purpose where removal steps lose their
// premise: an object far wider than the detection capability entering the camera's view across
// each image edge and corner, seen by a few pixels only. Every true point of it inside the
// sensor's part of S must lie in one of the sensor's shadow hulls, whatever the filters do.
#include "engine/sensor_stage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "kernels/footprint_dilation.h"
#include "kernels/intersect.h"
#include "sensors/look_at.h"
#include "sensors/raycast_scene.h"
#include "sensors/shape.h"
#include "sensors/surveilled_space.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

constexpr int kObject = 1, kKnown = 2, kRoom = 1000;

struct BorderCase {
  const char* edge;
  double dx, dy;  // direction in the image towards that edge (+x right, +y down)
};
constexpr BorderCase kEdges[] = {{"left", -1, 0},    {"right", 1, 0},   {"top", 0, -1},     {"bottom", 0, 1},
                                 {"top-left", -1, -1}, {"top-right", 1, -1}, {"bottom-left", -1, 1},
                                 {"bottom-right", 1, 1}};

struct Cell {
  Aabb clip_box = Aabb::from_min_max({-2, -2, 0.05}, {2, 2, 2.2});
  Sensor sensor;
  RaycastScene scene;
  int object = -1, known = -1;
  Shape shape;

  Cell(DepthKind kind, const Shape& s, bool with_known) : sensor(make_sensor(kind)), shape(s) {
    // Floor just below the box, walls far away: every other ray returns a depth beyond S.
    scene.set_pose(scene.add_box({30, 30, 0.1}, kRoom), Pose::translation({0, 0, -0.07}));
    object = shape.add_to(scene, kObject);
    if (with_known) known = scene.add_box({0.9, 0.9, 0.2}, kKnown);
  }
  static Sensor make_sensor(DepthKind kind) {
    Sensor::Config c;
    c.name = "cam";
    c.width = 96;
    c.height = 72;
    c.intrinsics = Intrinsics::from_fov(96, 72, 64, 50);
    c.depth_kind = kind;
    c.min_range = 0.2;
    c.max_range = 20;
    c.X_WS = look_at({0.2, -0.1, 3.4}, {0, 0, 0.8});
    return Sensor(c);
  }
  // World point seen at image point (x, y) at the given depth along the optical axis.
  Vec3 at_image(double x, double y, double z) const {
    const Vec3 r = sensor.ray_S(x, y);
    return sensor.X_WS() * (r * (z / r.z));
  }
};

// Places the object at image point `xy` (depth z) and counts the pixels that see it.
int place(Cell& cell, double x, double y, double z, Pose& X_WO, DepthImage& depth, IdImage& ids) {
  X_WO = Pose::translation(cell.at_image(x, y, z));
  cell.scene.set_pose(cell.object, X_WO);
  cell.scene.commit();
  cell.scene.render(cell.sensor, depth, ids);
  int n = 0;
  for (const std::int32_t id : ids.pixels) n += id == kObject;
  return n;
}

// Slides the object from the image centre out across the edge until min..max pixels see it.
bool slide_out(Cell& cell, const BorderCase& e, std::pair<int, int> pixels, double z, Pose& X_WO, DepthImage& depth,
               IdImage& ids, int& seen) {
  const double cx = cell.sensor.intrinsics().cx, cy = cell.sensor.intrinsics().cy;
  double lo = 0, hi = 2;  // fraction of the way to (and beyond) the edge
  auto point = [&](double s) {
    return std::pair{cx + e.dx * s * (cx + 0.5), cy + e.dy * s * (cy + 0.5)};
  };
  for (int it = 0; it < 60; ++it) {
    const double s = 0.5 * (lo + hi);
    const auto [x, y] = point(s);
    seen = place(cell, x, y, z, X_WO, depth, ids);
    if (seen >= pixels.first && seen <= pixels.second) return true;
    (seen < pixels.first ? hi : lo) = s;
  }
  return false;
}

// Every sampled true point of the object inside S (strictly) lies in one of the stage's hulls.
// Samples until 200 points inside S are checked (or 2 x 10^5 tried); returns how many were.
// With `seen_by`, only points whose nearest pixel there is within one pixel of one showing `id`
// count (the footprints the sliver's own pixels and their dilation answer for).
int expect_covered(const Cell& cell, const Pose& X_WO, const SensorStage::Output& out, const std::string& what,
                   const IdImage* seen_by = nullptr, int id = 0) {
  SurveilledSpace space(std::span<const Sensor>(&cell.sensor, 1), cell.clip_box);
  auto rng = testing::test_rng();
  std::vector<Vec3> samples;
  int inside = 0;
  for (int tried = 0; tried < testing::property_cases(200000) && inside < 200; tried += 20000) {
    samples.clear();
    cell.shape.sample_interior(rng, 20000, samples);
    for (const Vec3& p_O : samples) {
      const Vec3 p = X_WO * p_O;
      if (!space.polytope().contains(p, -1e-6)) continue;
      if (seen_by) {
        double u, v, depth;
        cell.sensor.project(p, u, v, depth);
        const int pu = static_cast<int>(std::lround(u)), pv = static_cast<int>(std::lround(v));
        bool near_id = false;
        for (int y = pv - 1; y <= pv + 1; ++y)
          for (int x = pu - 1; x <= pu + 1; ++x) near_id = near_id || (seen_by->contains(x, y) && seen_by->at(x, y) == id);
        if (!near_id) continue;
      }
      ++inside;
      bool covered = false;
      for (const ShadowHull& h : out.hulls) covered = covered || h.polytope.contains(p, 1e-6);
      EXPECT_TRUE(covered) << what << ": point (" << p.x << ", " << p.y << ", " << p.z << ") in S is in none of "
                           << out.hulls.size() << " hulls (" << out.speck_pixels << " speck pixels)";
      if (!covered) return inside;
    }
  }
  return inside;
}

struct Variant {
  const char* name;
  SensorStage::Config config;
};

std::vector<Variant> variants() {
  SensorStage::Config base;
  base.noise_margin = 0;
  base.known_margin = 0.02f;
  std::vector<Variant> v;
  v.push_back({"defaults (speck removal)", base});
  SensorStage::Config big = base;
  big.speck_pixels = 12;
  v.push_back({"speck_pixels 12", big});
  SensorStage::Config flying = base;
  flying.reject_flying_pixels = true;
  v.push_back({"flying-pixel rejection", flying});
  // Edge-preserving, as scenarios configure it (noise-free: a 1 cm gate).
  base.mean.gate_abs = 0.01f;
  SensorStage::Config mean = base;
  mean.mean_filter = true;
  v.push_back({"mean filter", mean});
  SensorStage::Config all = base;
  all.reject_flying_pixels = true;
  all.mean_filter = true;
  all.speck_pixels = 12;
  v.push_back({"every filter", all});
  SensorStage::Config exact = base;
  exact.known_hull_slack = 0;  // the known hulls from every near point the exact reduction keeps
  v.push_back({"exact known hulls", exact});
  return v;
}

const Shape kShapes[] = {Shape::box({0.45, 0.35, 0.5}), Shape::sphere(0.25), Shape::capsule(0.15, 0.5)};

TEST(SensorStageBorder, AnObjectEnteringTheViewAtAnyEdgeIsKept) {
  int cases = 0, with_points = 0;
  const std::vector<Variant> variants_ = variants();
  for (const DepthKind kind : {DepthKind::radial, DepthKind::planar})
    for (const Shape& shape : kShapes)
      for (const BorderCase& e : kEdges)
        for (const auto& pixels : {std::pair{1, 2}, std::pair{3, 6}}) {
          Cell cell(kind, shape, false);
          Pose X_WO;
          DepthImage depth;
          IdImage ids;
          int seen = 0;
          ASSERT_TRUE(slide_out(cell, e, pixels, 2.2, X_WO, depth, ids, seen)) << e.edge;
          ++cases;
          for (const Variant& v : variants_) {
            SensorStage stage(cell.sensor, 0, cell.clip_box, v.config);
            SensorStage::Output out;
            ASSERT_EQ(stage.run({depth.pixels, {}, {}}, out), SensorStage::Status::ok);
            const int checked = expect_covered(cell, X_WO, out,
                                               std::string(to_string(kind)) + " " + to_string(shape.type) + " at the " +
                                                   e.edge + " edge, " + std::to_string(seen) + " pixels, " + v.name);
            if (&v == &variants_[0]) with_points += checked > 0;
          }
        }
  // A sliver seen by one pixel may lie wholly in the border strip outside S; most do not.
  EXPECT_GT(with_points, cases / 2);
}

TEST(SensorStageBorder, AnObjectInFrontOfAKnownBodyAtTheEdgeIsKept) {
  // The known body fills the image's border region behind the object: the object's few pixels are
  // unknown pixels next to known ones and the border — not a hole of the known body.
  for (const DepthKind kind : {DepthKind::radial, DepthKind::planar})
    for (const BorderCase& e : kEdges) {
      Cell cell(kind, Shape::sphere(0.2), true);
      Pose X_WO;
      DepthImage depth, vdepth;
      IdImage ids, vids;
      int seen = 0;
      ASSERT_TRUE(slide_out(cell, e, {1, 4}, 2.0, X_WO, depth, ids, seen)) << e.edge;
      // The known body just behind the object, straddling the same border.
      const double cx = cell.sensor.intrinsics().cx, cy = cell.sensor.intrinsics().cy;
      const Vec3 behind = cell.at_image(cx + e.dx * (cx + 0.5), cy + e.dy * (cy + 0.5), 2.6);
      cell.scene.set_pose(cell.known, Pose::translation(behind));
      cell.scene.commit();
      cell.scene.render(cell.sensor, depth, ids);
      cell.scene.set_enabled(cell.object, false);
      cell.scene.commit();
      cell.scene.render(cell.sensor, vdepth, vids);
      std::vector<std::int32_t> links(vids.pixels.size());
      int known_pixels = 0;
      for (size_t p = 0; p < links.size(); ++p) {
        links[p] = vids.pixels[p] == kKnown ? 0 : -1;
        known_pixels += links[p] == 0;
      }
      ASSERT_GT(known_pixels, 20) << e.edge;
      for (const Variant& v : variants()) {
        SensorStage stage(cell.sensor, 0, cell.clip_box, v.config);
        SensorStage::Output out;
        ASSERT_EQ(stage.run({depth.pixels, vdepth.pixels, links}, out), SensorStage::Status::ok);
        expect_covered(cell, X_WO, out,
                       std::string(to_string(kind)) + " sphere before a known body at the " + e.edge + " edge, " +
                           std::to_string(seen) + " pixels, " + v.name);
      }
    }
}

TEST(SensorStageKnown, AnObjectPeekingOutFromBehindAKnownBodyIsKept) {
  // The object stands behind the known body and shows a few pixels beside its silhouette: they are
  // unknown pixels next to known ones that are nearer — the rest of the object is hidden behind
  // the body, so they are not a hole of the body to be joined to it.
  int placed = 0;
  for (const DepthKind kind : {DepthKind::radial, DepthKind::planar})
    for (const BorderCase& e : kEdges) {
      Cell cell(kind, Shape::sphere(0.2), true);
      const double cx = cell.sensor.intrinsics().cx, cy = cell.sensor.intrinsics().cy;
      cell.scene.set_pose(cell.known, Pose::translation(cell.at_image(cx, cy, 2.0)));
      Pose X_WO;
      DepthImage depth, vdepth;
      IdImage ids, vids;
      int seen = 0;
      for (double s = 0; s < 0.5 && !(seen >= 1 && seen <= 4); s += 0.002)
        seen = place(cell, cx + e.dx * s * cx, cy + e.dy * s * cy, 2.6, X_WO, depth, ids);
      if (!(seen >= 1 && seen <= 4)) continue;  // stepped over the few-pixel band
      ++placed;
      cell.scene.set_enabled(cell.object, false);
      cell.scene.commit();
      cell.scene.render(cell.sensor, vdepth, vids);
      std::vector<std::int32_t> links(vids.pixels.size());
      for (size_t p = 0; p < links.size(); ++p) links[p] = vids.pixels[p] == kKnown ? 0 : -1;
      for (const Variant& v : variants()) {
        SensorStage stage(cell.sensor, 0, cell.clip_box, v.config);
        SensorStage::Output out;
        ASSERT_EQ(stage.run({depth.pixels, vdepth.pixels, links}, out), SensorStage::Status::ok);
        // Known-keyed hulls count: whether they explain the object is the known space's question
        // (decided over every sensor, tested in the conservativeness suite with a robot).
        expect_covered(cell, X_WO, out,
                       std::string(to_string(kind)) + " sphere behind a known body towards the " + e.edge + ", " +
                           std::to_string(seen) + " pixels, " + v.name,
                       &ids, kObject);
      }
    }
  EXPECT_GT(placed, 8);
}

TEST(SensorStageKnown, ARealKnownBodySplitByDepthStepsIsOneHullInsideItsVirtualHull) {
  // The real image of the known body reads 0.3 m farther in a band of columns across it (as
  // multipath or a mixed reading may): still known pixels (no nearer than the virtual surface), but
  // three depth-continuous pieces. With join_known_segments they are one real segment: one hull,
  // holding each piece's hull (as built without the join) and lying in the virtual segment's hull,
  // as every real known hull must (tuples of known hulls only are then known space by construction).
  int split_cases = 0;
  for (const DepthKind kind : {DepthKind::radial, DepthKind::planar}) {
    Cell cell(kind, Shape::sphere(0.1), true);
    const double cx = cell.sensor.intrinsics().cx, cy = cell.sensor.intrinsics().cy;
    cell.scene.set_pose(cell.known, Pose{cell.sensor.X_WS().R, cell.at_image(cx, cy, 2.6)});
    cell.scene.set_enabled(cell.object, false);
    cell.scene.commit();
    DepthImage depth, vdepth;
    IdImage ids, vids;
    cell.scene.render(cell.sensor, vdepth, vids);
    depth = vdepth;
    const int w = cell.sensor.width(), band = static_cast<int>(std::lround(cx));
    for (int y = 0; y < cell.sensor.height(); ++y)
      for (int x = band - 1; x <= band + 1; ++x)
        if (vids.at(x, y) == kKnown) depth.pixels[static_cast<size_t>(y) * w + x] += 0.3f;
    std::vector<std::int32_t> links(vids.pixels.size());
    for (size_t p = 0; p < links.size(); ++p) links[p] = vids.pixels[p] == kKnown ? 0 : -1;
    for (const Variant& v : variants()) {
      const std::string what = std::string(to_string(kind)) + ", " + v.name;
      SensorStage::Config split_config = v.config;
      split_config.join_known_segments = false;
      SensorStage joined(cell.sensor, 0, cell.clip_box, v.config), split(cell.sensor, 0, cell.clip_box, split_config);
      SensorStage::Output j, s;
      ASSERT_EQ(joined.run({depth.pixels, vdepth.pixels, links}, j), SensorStage::Status::ok);
      ASSERT_EQ(split.run({depth.pixels, vdepth.pixels, links}, s), SensorStage::Status::ok);
      ASSERT_EQ(j.known_hulls.size(), 1u) << what;
      const ConvexPolytope& virtual_hull = j.known_hulls[0].polytope;
      std::vector<const ConvexPolytope*> known_j, known_s;
      for (const ShadowHull& h : j.hulls)
        if (h.link >= 0) known_j.push_back(&h.polytope);
      for (const ShadowHull& h : s.hulls)
        if (h.link >= 0) known_s.push_back(&h.polytope);
      ASSERT_EQ(known_j.size(), 1u) << what;
      if (known_s.size() < 2) continue;  // a filter took the band out (flying-pixel rejection)
      ++split_cases;
      EXPECT_EQ(j.robot_pixels, s.robot_pixels) << what;
      // Compared inside the clip box (a near point beyond the box exit is no part of a shadow there).
      PolytopeClipper clipper;
      ConvexPolytope in_box = *known_j[0];
      ASSERT_TRUE(clipper.clip(in_box, cell.clip_box)) << what;
      for (const Vec3& p : in_box.vertices())
        EXPECT_TRUE(virtual_hull.contains(p, 1e-6)) << what << ": the joined hull leaves the virtual one";
      for (const ConvexPolytope* part : known_s) {
        ConvexPolytope q = *part;
        if (!clipper.clip(q, cell.clip_box)) continue;
        for (const Vec3& p : q.vertices())
          EXPECT_TRUE(known_j[0]->contains(p, 1e-6)) << what << ": a piece's hull is not in the joined one";
      }
    }
  }
  EXPECT_GE(split_cases, 6) << "the band split the body in too few variants";
}

TEST(SensorStageKnown, KnownHullSlackKeepsEachVirtualHullInsideTheExactOne) {
  // With known_hull_slack the virtual hulls have fewer points but lie inside the exact virtual
  // hulls (the known space does not grow), and the real known hulls inside them.
  int compared = 0;
  long points_exact = 0, points_slack = 0;
  for (const DepthKind kind : {DepthKind::radial, DepthKind::planar})
    for (const Shape& shape : kShapes) {
      Cell cell(kind, shape, true);
      const double cx = cell.sensor.intrinsics().cx, cy = cell.sensor.intrinsics().cy;
      cell.scene.set_pose(cell.known, Pose{cell.sensor.X_WS().R, cell.at_image(cx, cy, 2.4)});
      cell.scene.set_enabled(cell.object, false);
      cell.scene.commit();
      DepthImage vdepth;
      IdImage vids;
      cell.scene.render(cell.sensor, vdepth, vids);
      std::vector<std::int32_t> links(vids.pixels.size());
      for (size_t p = 0; p < links.size(); ++p) links[p] = vids.pixels[p] == kKnown ? 0 : -1;
      SensorStage::Config exact_config;
      exact_config.noise_margin = 0;
      exact_config.known_margin = 0.02f;
      exact_config.known_hull_slack = 0;
      SensorStage::Config slack_config = exact_config;
      slack_config.known_hull_slack = 0.002;  // the default, and the most a 2 cm tolerance allows
      SensorStage exact(cell.sensor, 0, cell.clip_box, exact_config), loose(cell.sensor, 0, cell.clip_box, slack_config);
      SensorStage::Output e, l;
      ASSERT_EQ(exact.run({vdepth.pixels, vdepth.pixels, links}, e), SensorStage::Status::ok);
      ASSERT_EQ(loose.run({vdepth.pixels, vdepth.pixels, links}, l), SensorStage::Status::ok);
      ASSERT_EQ(e.known_hulls.size(), l.known_hulls.size());
      PolytopeClipper clipper;
      for (size_t h = 0; h < l.known_hulls.size(); ++h) {
        ConvexPolytope in_box = l.known_hulls[h].polytope;
        if (!clipper.clip(in_box, cell.clip_box)) continue;
        ++compared;
        points_exact += static_cast<long>(e.known_hulls[h].polytope.vertices().size());
        points_slack += static_cast<long>(l.known_hulls[h].polytope.vertices().size());
        for (const Vec3& p : in_box.vertices())
          EXPECT_TRUE(e.known_hulls[h].polytope.contains(p, 1e-6)) << to_string(kind) << ": the slack hull leaves the exact one";
      }
      for (const ShadowHull& r : l.hulls) {
        if (r.link < 0) continue;
        ConvexPolytope in_box = r.polytope;
        if (!clipper.clip(in_box, cell.clip_box)) continue;
        for (const Vec3& p : in_box.vertices())
          EXPECT_TRUE(l.known_hulls[0].polytope.contains(p, 1e-6)) << to_string(kind) << ": a real known hull leaves its virtual one";
      }
    }
  EXPECT_GE(compared, 6);
  EXPECT_LT(points_slack, points_exact);  // curved bodies: fewer vertices
}

TEST(SensorStageSpecks, AnIsolatedOutlierInFreeSpaceIsStillRemoved) {
  // The rule keeps what it must remove: a 2-pixel outlier well inside the image, in front of the
  // floor, leaves no hull; the same outlier at the border is kept.
  Cell cell(DepthKind::planar, Shape::sphere(0.1), false);
  cell.scene.set_enabled(cell.object, false);
  cell.scene.commit();
  DepthImage depth;
  IdImage ids;
  cell.scene.render(cell.sensor, depth, ids);
  SensorStage::Config config;
  config.noise_margin = 0;
  for (const bool at_border : {false, true}) {
    DepthImage d = depth;
    const int u = at_border ? 0 : 40, v = 30;
    d.at(u, v) = d.at(u, v + 1) = 1.5f;
    SensorStage stage(cell.sensor, 0, cell.clip_box, config);
    SensorStage::Output out;
    for (int cycle = 0; cycle < 2; ++cycle) {  // counts are per run, not accumulated
      ASSERT_EQ(stage.run({d.pixels, {}, {}}, out), SensorStage::Status::ok);
      EXPECT_EQ(out.hulls.size(), at_border ? 1u : 0u) << (at_border ? "at the border" : "inside");
      EXPECT_EQ(out.speck_pixels, at_border ? 0 : 2);
    }
  }
}

// The virtual pass on the full image, step by step (the oracle of the windowed pass).
void full_image_known_near(const Cell& cell, const SensorStage::Config& c, std::span<const float> vdepth,
                           std::span<const std::int32_t> links, std::vector<float>& near,
                           std::vector<std::int32_t>& ids) {
  const ImageShape shape{cell.sensor.width(), cell.sensor.height()};
  const RayGrid& rays = cell.sensor.center_rays();
  RayBoxClip clip;
  clip_rays_to_box(PixelRays{rays.x_W, rays.y_W, rays.z_W, rays.range_factor}, cell.sensor.origin_W(), cell.clip_box,
                   clip);
  std::vector<float> mean;
  if (c.mean_filter) {
    depth_mean_3x3(vdepth, shape, c.mean, mean);
    vdepth = mean;
  }
  const float keep = static_cast<float>(
      std::max(0.0, 1.0 - c.footprint_slope / std::min(cell.sensor.intrinsics().fx, cell.sensor.intrinsics().fy)));
  const ShadowConfig sc{.noise_margin = c.known_margin,
                        .noise_margin_per_m = c.known_margin_per_m,
                        .min_range = 0,
                        .max_range = std::numeric_limits<float>::infinity(),
                        .invalid_is_empty = true,
                        .near_keep = keep};
  ShadowIntervals iv;
  shadow_intervals(clip, rays.range_factor, vdepth, sc, iv);
  near = iv.near_depth;
  ids.assign(links.begin(), links.end());
  for (size_t p = 0; p < near.size(); ++p)
    if (ids[p] < 0 || near[p] == std::numeric_limits<float>::infinity()) {
      near[p] = std::numeric_limits<float>::infinity();
      ids[p] = -1;
    }
  std::vector<float> d;
  std::vector<std::int32_t> k;
  for (int pass = 0; pass < (c.dilate_footprints ? 1 : 0) + c.extra_known_dilations; ++pass) {
    reference::dilate_footprints(near, ids, shape, d, k);
    near.swap(d);
    ids.swap(k);
  }
}

TEST(SensorStageKnown, WindowedVirtualPassEqualsTheFullImageOne) {
  // The virtual pass runs on the window around the known pixels only; its near depths and links
  // must be those of the same steps on the whole image, bit for bit, as the window moves over the
  // image (touching every border) from one run of a stage to the next.
  Cell cell(DepthKind::radial, Shape::sphere(0.2), true);
  const int w = cell.sensor.width(), h = cell.sensor.height();
  std::vector<SensorStage::Config> configs(4);
  configs[1].mean_filter = true;
  configs[1].mean.gate_abs = 0.05f;
  configs[2].extra_known_dilations = 0;
  configs[3].dilate_footprints = false;
  configs[3].extra_known_dilations = 2;
  configs[3].mean_filter = true;
  // The reference pulls by the known margin itself (the slack's smaller pull is not the window's
  // question).
  for (SensorStage::Config& c : configs) c.known_hull_slack = 0;
  std::vector<float> vdepth(static_cast<size_t>(w) * h), real(vdepth.size(), 3.0f), near;
  std::vector<std::int32_t> links(vdepth.size()), ids;
  for (const SensorStage::Config& c : configs) {
    SensorStage stage(cell.sensor, 0, cell.clip_box, c);
    SensorStage::Output out;
    for (int k = 0; k < testing::property_cases(60); ++k) {
      auto rng = testing::case_rng(k);
      std::uniform_real_distribution<float> depth(1.0f, 4.0f);
      std::fill(vdepth.begin(), vdepth.end(), std::numeric_limits<float>::infinity());
      std::fill(links.begin(), links.end(), -1);
      const int blobs = static_cast<int>(rng() % 4);  // 0: no known pixel at all
      for (int b = 0; b < blobs; ++b) {
        const int x0 = static_cast<int>(rng() % w), y0 = static_cast<int>(rng() % h);
        const int x1 = std::min(w, x0 + 1 + static_cast<int>(rng() % (w / 2))),
                  y1 = std::min(h, y0 + 1 + static_cast<int>(rng() % (h / 2)));
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const size_t p = static_cast<size_t>(y) * w + x;
            vdepth[p] = depth(rng);
            links[p] = rng() % 16 == 0 ? -1 : b;  // holes inside a body's silhouette too
          }
      }
      ASSERT_EQ(stage.run({real, vdepth, links}, out), SensorStage::Status::ok);
      full_image_known_near(cell, c, vdepth, links, near, ids);
      const auto got = stage.virtual_near_depth();
      const auto got_ids = stage.virtual_link_ids();
      ASSERT_EQ(got.size(), near.size());
      size_t differ = 0;
      for (size_t p = 0; p < near.size(); ++p)
        differ += std::memcmp(&got[p], &near[p], sizeof(float)) != 0 || got_ids[p] != ids[p];
      EXPECT_EQ(differ, 0u) << testing::case_label(k) << ", " << blobs << " bodies";
    }
  }
}

TEST(SensorStageFlyingPixels, TheFringeOfKeptMixedPixelsJoinsTheSurfaceItBorders) {
  // A box seen from above with a column of mixed pixels beyond its right edge (halfway between
  // its top and the floor beyond S): the resolution keeps some of them (nothing else in their
  // windows is as near), and dilation spreads their readings one pixel farther. That fringe is
  // depth-discontinuous with the box top, yet it is labelled as part of the box's segment, so the
  // stage makes one unknown hull; without the filter (no kept pixels, nothing joined) the mixed
  // column is a segment of its own. The object stays covered either way.
  for (const DepthKind kind : {DepthKind::radial, DepthKind::planar}) {
    Cell cell(kind, Shape::box({0.45, 0.35, 0.5}), false);
    Pose X_WO;
    DepthImage depth;
    IdImage ids;
    const double cx = cell.sensor.intrinsics().cx, cy = cell.sensor.intrinsics().cy;
    ASSERT_GT(place(cell, cx, cy, 2.6, X_WO, depth, ids), 100);
    int mixed = 0;
    for (int y = 0; y < depth.height; ++y) {
      int last = -1;
      for (int x = 0; x < depth.width; ++x)
        if (ids.at(x, y) == kObject) last = x;
      if (last < 0 || last + 1 >= depth.width || ids.at(last + 1, y) != kRoom) continue;
      depth.at(last + 1, y) = 0.5f * (depth.at(last, y) + depth.at(last + 1, y));
      ++mixed;
    }
    ASSERT_GT(mixed, 8);
    SensorStage::Config config;
    config.noise_margin = 0;
    for (const bool filter : {true, false}) {
      config.reject_flying_pixels = filter;
      SensorStage stage(cell.sensor, 0, cell.clip_box, config);
      SensorStage::Output out;
      ASSERT_EQ(stage.run({depth.pixels, {}, {}}, out), SensorStage::Status::ok);
      const std::string what = std::string(to_string(kind)) + (filter ? ", filter on" : ", filter off");
      if (filter) {
        // The fringe exists: pixels beyond the mixed column whose near depth is farther than the
        // box top's by more than the labeller's jump.
        int fringe = 0;
        const auto near = stage.near_depth();
        const auto labels = stage.labels();
        const int w = depth.width;
        const float box_near = near[static_cast<size_t>(std::lround(cy)) * w + static_cast<int>(std::lround(cx))];
        for (size_t p = 0; p < near.size(); ++p)
          if (labels[p] > 0 && near[p] < std::numeric_limits<float>::infinity() &&
              near[p] > box_near + 0.2f)
            ++fringe;
        EXPECT_GT(fringe, 3) << what;
        EXPECT_EQ(out.hulls.size(), 1u) << what;
      } else {
        EXPECT_GE(out.hulls.size(), 2u) << what;
      }
      expect_covered(cell, X_WO, out, what);
    }
  }
}

}  // namespace
}  // namespace cellwatch
