// ObjectAttribution: the report's explanation of an object agrees with a brute-force recount of
// the engine's own labels and the frame, on random synthetic images and on a real stop (the
// paper's person crossing, whose colliding object is the person); a segment at a known body is
// told apart: the body's own pixels measured too near, or an object in front of or beside it.
#include "engine/object_attribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/ground_truth.h"
#include "kernels/shadow_interval.h"
#include "sensors/look_at.h"
#include "tests/engine/scenario_rig.h"
#include "tests/kernels/allocation_counter.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

// The recount: per pixel of the segment, the frame's value decides the cause.
void expect_matches_recount(const SegmentExplanation& e, const ObjectAttribution::SensorView& v, int segment) {
  ASSERT_EQ(e.segment, segment);
  const int w = v.sensor->width();
  int pixels = 0, u0 = w, v0 = v.sensor->height(), u1 = -1, v1 = -1, invalid = 0, beyond = 0, nearer = 0;
  for (size_t p = 0; p < v.labels.size(); ++p) {
    if (v.labels[p] != segment + 1) continue;
    ++pixels;
    const int u = static_cast<int>(p % w), y = static_cast<int>(p / w);
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, y), v1 = std::max(v1, y);
    const float d = v.depth[p];
    if (!(d > 0 && std::isfinite(d))) ++invalid;
    else if (d > v.sensor->max_range()) ++beyond;
    else if (d < v.sensor->min_range()) ++nearer;
  }
  EXPECT_EQ(e.pixels, pixels);
  if (pixels == 0) return;
  EXPECT_EQ(e.u_min, u0);
  EXPECT_EQ(e.u_max, u1);
  EXPECT_EQ(e.v_min, v0);
  EXPECT_EQ(e.v_max, v1);
  EXPECT_EQ(e.no_reading, invalid);
  EXPECT_EQ(e.beyond_range, beyond);
  EXPECT_EQ(e.nearer_than_min, nearer);
  EXPECT_EQ(e.surface + e.boundary + e.beyond_box + e.no_reading + e.beyond_range + e.nearer_than_min + e.in_front, pixels);
}

// The synthetic images' camera: 24x18 pixels, 0.5-5 m.
Sensor small_sensor() {
  Sensor::Config c;
  c.name = "cam";
  c.width = 24;
  c.height = 18;
  c.intrinsics = Intrinsics::from_fov(24, 18, 50, 38);
  c.depth_kind = DepthKind::radial;
  c.min_range = 0.5;
  c.max_range = 5;
  c.X_WS = look_at({0, 0, 3}, {1, 1, 0});
  return Sensor(c);
}

TEST(ObjectAttribution, CountsBoxesAndKindsMatchABruteForceRecount) {
  const Sensor sensor = small_sensor();
  const size_t n = static_cast<size_t>(sensor.pixel_count());
  const int cases = testing::property_cases(300);
  for (int k = 0; k < cases; ++k) {
    auto rng = testing::case_rng(k);
    std::uniform_int_distribution<int> segs(1, 6), pick(0, 9);
    const int hull_count = segs(rng);
    std::vector<ShadowHull> hulls(static_cast<size_t>(hull_count));
    for (int h = 0; h < hull_count; ++h) hulls[static_cast<size_t>(h)].link = pick(rng) < 3 ? 0 : -1;
    std::vector<std::int32_t> labels(n);
    std::vector<float> depth(n), near(n), t_near(n), t_far(n), virtual_near(n);
    std::vector<std::uint8_t> cls(n);
    for (size_t p = 0; p < n; ++p) {
      labels[p] = std::uniform_int_distribution<int>(0, hull_count)(rng);
      const int v = pick(rng);
      depth[p] = v == 0 ? NAN : v == 1 ? 0.0f : v == 2 ? 7.0f : v == 3 ? 0.2f : 1.0f + 0.3f * static_cast<float>(v);
      cls[p] = static_cast<std::uint8_t>(v <= 3 || v == 4 ? PixelClass::kHidden : PixelClass::kSurface);
      t_near[p] = 1.0f;
      t_far[p] = v == 5 ? 1.01f : 3.0f;  // one value in the boundary band of a 3 cm margin
      near[p] = cls[p] == static_cast<std::uint8_t>(PixelClass::kHidden)
                    ? 0.0f
                    : std::uniform_real_distribution<float>(1.0f, 3.0f)(rng);
      // A known body's image over some pixels, up to 0.3 m nearer or farther than the measurement.
      virtual_near[p] = pick(rng) < 4 ? INFINITY : std::max(near[p], 1.0f) + std::uniform_real_distribution<float>(-0.3f, 0.3f)(rng);
    }
    const ObjectAttribution::SensorView view{&sensor, depth, labels, hulls, cls, t_near, t_far, near, 0.03f, 0.0f,
                                             virtual_near};
    const int h = std::uniform_int_distribution<int>(0, hull_count - 1)(rng);
    FusedObject o;
    o.tuple = {h};
    std::vector<SegmentExplanation> out;
    // Without the segment's pixel box (the whole image scanned), then with it (the stage's hulls
    // carry it): the same explanation.
    for (const bool boxed : {false, true}) {
      if (boxed) {
        ShadowHull& b = hulls[static_cast<size_t>(h)];
        b.x_min = b.y_min = 1000, b.x_max = b.y_max = -1;
        for (size_t p = 0; p < n; ++p) {
          if (labels[p] != h + 1) continue;
          const int x = static_cast<int>(p % 24), y = static_cast<int>(p / 24);
          b.x_min = std::min(b.x_min, x), b.x_max = std::max(b.x_max, x);
          b.y_min = std::min(b.y_min, y), b.y_max = std::max(b.y_max, y);
        }
      }
      ObjectAttribution().explain(o, std::span<const ObjectAttribution::SensorView>(&view, 1), out);
      ASSERT_EQ(out.size(), 1u);
      const SegmentExplanation& e = out[0];
      expect_matches_recount(e, view, h);
      if (e.pixels == 0) continue;
      EXPECT_EQ(e.in_front, [&] {
        int f = 0;
        for (size_t p = 0; p < n; ++p)  // a valid reading on a hidden ray: a surface in front of the box
          f += labels[p] == h + 1 && depth[p] > 0.5f && depth[p] < 5.0f &&
               cls[p] == static_cast<std::uint8_t>(PixelClass::kHidden);
        return f;
      }()) << testing::case_label(k);
      // Contacts with known pixels, recounted pair by pair; pixels on the bodies' image.
      int contacts = 0, on_known = 0, unmatched = 0;
      if (hulls[static_cast<size_t>(h)].link < 0)
        for (size_t p = 0; p < n; ++p) {
          if (labels[p] != h + 1) continue;
          const int x = static_cast<int>(p % 24), y = static_cast<int>(p / 24);
          for (const auto& [dx, dy] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
            if (x + dx < 0 || x + dx >= 24 || y + dy < 0 || y + dy >= 18) continue;
            const size_t q = static_cast<size_t>((y + dy) * 24 + x + dx);
            contacts += labels[q] != 0 && hulls[static_cast<size_t>(labels[q] - 1)].link >= 0;
          }
          if (virtual_near[p] < INFINITY) {
            ++on_known;
            unmatched += near[p] > 0 && virtual_near[p] - near[p] <= 0.1f;
          }
        }
      EXPECT_EQ(e.known_contacts, contacts) << testing::case_label(k);
      EXPECT_EQ(e.on_known, on_known) << testing::case_label(k);
      EXPECT_EQ(e.unmatched, unmatched) << testing::case_label(k);
      if (hulls[static_cast<size_t>(h)].link >= 0) EXPECT_EQ(e.kind, SegmentKind::known);
      else EXPECT_TRUE(is_hidden(e.kind)) << to_string(e.kind);  // every random segment holds a hidden ray
      if (is_hidden(e.kind)) {
        EXPECT_EQ(e.kind, hidden_kind(e));
      }
      // Once `out` has its capacity, explaining allocates nothing (it runs in every cycle).
      const auto before = testing::allocation_count();
      ObjectAttribution().explain(o, std::span<const ObjectAttribution::SensorView>(&view, 1), out);
      EXPECT_EQ(testing::allocation_count(), before);
    }
  }
  // A cover's missing sensor is reported as not intersected.
  FusedObject cover;
  cover.tuple = {-1};
  std::vector<SegmentExplanation> out;
  const ObjectAttribution::SensorView empty{&sensor, {}, {}, {}, {}, {}, {}, {}, 0, 0, {}};
  ObjectAttribution().explain(cover, std::span<const ObjectAttribution::SensorView>(&empty, 1), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, SegmentKind::not_intersected);
}

TEST(ObjectAttribution, TellsAnObjectAtAKnownBodyFromTheBodysOwnUnrecognisedPixels) {
  const Sensor sensor = small_sensor();
  const size_t n = static_cast<size_t>(sensor.pixel_count());
  // The body's virtual image: columns 4-14 of rows 6-11 at 2.9 m. Measured there: columns 8-11 the
  // body (3 m), 12-14 an object 0.9 m in front of its image, 4-7 a surface 5 cm in front of it (the
  // body's pixels measured too near). Rows 12-13 below the body's columns: an object beside it, off
  // its image. Columns 18-20 of rows 0-2: a surface away from it.
  std::vector<ShadowHull> hulls(6);
  hulls[0].link = 0;
  std::vector<std::int32_t> labels(n, 0);
  std::vector<float> depth(n, INFINITY), near(n, INFINITY), t_near(n, INFINITY), t_far(n, INFINITY);
  std::vector<float> virtual_near(n, INFINITY);
  std::vector<std::uint8_t> cls(n, static_cast<std::uint8_t>(PixelClass::kEmpty));
  const auto paint = [&](int x0, int x1, int y0, int y1, int label, float d) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const size_t p = static_cast<size_t>(y) * 24 + x;
        labels[p] = label;
        depth[p] = near[p] = t_near[p] = d;
        t_far[p] = d + 1;
        cls[p] = static_cast<std::uint8_t>(PixelClass::kSurface);
      }
  };
  for (int y = 6; y <= 11; ++y)
    for (int x = 4; x <= 14; ++x) virtual_near[static_cast<size_t>(y) * 24 + x] = 2.9f;
  paint(8, 11, 6, 11, 1, 3.0f);
  paint(12, 14, 6, 11, 2, 2.0f);
  paint(4, 7, 6, 11, 3, 2.85f);
  paint(8, 11, 12, 13, 4, 3.0f);
  paint(18, 20, 0, 2, 5, 2.0f);
  // A hidden ray above the body (segment 6): a contact, off the body's image.
  labels[5 * 24 + 9] = 6;
  near[5 * 24 + 9] = 0;
  depth[5 * 24 + 9] = NAN;
  cls[5 * 24 + 9] = static_cast<std::uint8_t>(PixelClass::kHidden);
  const ObjectAttribution::SensorView view{&sensor, depth, labels, hulls, cls, t_near, t_far, near, 0.03f, 0.0f,
                                           virtual_near};
  const auto explain = [&](int h) {
    FusedObject o;
    o.tuple = {h};
    std::vector<SegmentExplanation> out;
    ObjectAttribution().explain(o, std::span<const ObjectAttribution::SensorView>(&view, 1), out);
    return out.at(0);
  };
  const SegmentExplanation front = explain(1), own = explain(2), beside = explain(3), away = explain(4),
                           hidden = explain(5);
  EXPECT_EQ(front.kind, SegmentKind::object_at_known);
  EXPECT_EQ(front.known_contacts, 6);  // one per row along the shared edge
  EXPECT_EQ(front.on_known, 18);
  EXPECT_EQ(front.unmatched, 0);
  EXPECT_EQ(own.kind, SegmentKind::near_known);
  EXPECT_EQ(own.known_contacts, 6);
  EXPECT_EQ(own.on_known, 24);
  EXPECT_EQ(own.unmatched, 24);
  EXPECT_EQ(beside.kind, SegmentKind::object_at_known);
  EXPECT_EQ(beside.known_contacts, 4);
  EXPECT_EQ(beside.on_known, 0);
  EXPECT_EQ(away.kind, SegmentKind::surface);
  EXPECT_EQ(away.known_contacts, 0);
  EXPECT_EQ(hidden.kind, SegmentKind::no_reading);
  EXPECT_EQ(hidden.known_contacts, 1);
  EXPECT_EQ(hidden.on_known, 0);
  EXPECT_EQ(explain(0).known_contacts, 0);  // a known segment's own contacts are not counted
  // Without known bodies' images, a segment touching known pixels is an object at them.
  ObjectAttribution::SensorView without = view;
  without.virtual_near = {};
  std::vector<SegmentExplanation> out;
  FusedObject o;
  o.tuple = {2};
  ObjectAttribution().explain(o, std::span<const ObjectAttribution::SensorView>(&without, 1), out);
  EXPECT_EQ(out.at(0).kind, SegmentKind::object_at_known);
  EXPECT_EQ(out.at(0).on_known, 0);
}

TEST(ObjectAttribution, APersonsCollisionIsExplainedByMeasuredSegments) {
  testing::ScenarioRig rig("tests/engine/data/person_crossing.yaml");
  GroundTruth truth(rig.sc.cell, &*rig.sc.robot, rig.sc.engine.known_objects, rig.engine.surveilled_space());
  for (int k = 0; k < rig.sc.cell.run.frames; ++k) {
    const CycleReport& r = rig.cycle(k, false);
    if (!r.collision) {
      if (r.closest_zone >= 0) {
        EXPECT_EQ(r.closest_explain.size(), rig.engine.sensors().size());
      }
      continue;
    }
    const FusedObject& o = r.fused_objects[static_cast<size_t>(r.collision_object)];
    ASSERT_EQ(r.collision_explain.size(), rig.engine.sensors().size());
    int measured = 0;
    for (size_t i = 0; i < r.collision_explain.size(); ++i) {
      const SegmentExplanation& e = r.collision_explain[i];
      EXPECT_EQ(e.sensor, static_cast<int>(i));
      ASSERT_EQ(e.segment, o.tuple[i]);
      EXPECT_EQ(e.pixels, rig.engine.hulls(static_cast<int>(i))[static_cast<size_t>(e.segment)].pixels);
      const ObjectAttribution::SensorView v{&rig.engine.sensors()[i], rig.depth()[i].pixels, rig.engine.labels(static_cast<int>(i)),
                                            rig.engine.hulls(static_cast<int>(i)), {}, {}, {}, {}, 0, 0, {}};
      expect_matches_recount(e, v, e.segment);
      measured += e.kind == SegmentKind::surface || e.kind == SegmentKind::near_known ||
                  e.kind == SegmentKind::object_at_known || e.kind == SegmentKind::boundary_band;
      EXPECT_FALSE(is_hidden(e.kind)) << to_string(e.kind);
    }
    // Noise-free, the person is seen: a measured surface in some sensor (the other may see that
    // space behind the robot, a known segment), nothing hidden, and the object is real.
    EXPECT_GE(measured, 1);
    truth.set_time(r.time, rig.robot->q());
    std::vector<GroundTruth::Kind> kinds;
    truth.classify(r.fused_objects, kinds);
    EXPECT_EQ(kinds[static_cast<size_t>(r.collision_object)], GroundTruth::Kind::object);
    return;
  }
  FAIL() << "no collision as the person walks by";
}

}  // namespace
}  // namespace cellwatch
