#include "tools/cell_picture.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "tools/text_format.h"

namespace cellwatch::tools {

namespace {

const Rgb kGrey{205, 205, 205}, kGreen{40, 150, 60}, kOrange{240, 150, 30}, kBlue{40, 80, 220},
    kPaleBlue{150, 170, 235}, kBlack{0, 0, 0}, kSpace{235, 240, 250}, kSpaceEdge{120, 140, 200}, kMark{0, 0, 0};

// One projection of the world onto the picture: x to the right, `up` (1: y, 2: z) upwards.
struct View {
  Aabb area;
  int up = 1;
  double scale = 1;  // pixels per metre
  int x0 = 0, y0 = 0, w = 0, h = 0;
  Pixel2 px(const Vec3& p) const {
    const double v = up == 1 ? p.y : p.z, vmax = up == 1 ? area.max.y : area.max.z;
    return {x0 + (p.x - area.min.x) * scale, y0 + (vmax - v) * scale};
  }
  std::vector<Pixel2> px(std::span<const Vec3> points) const {
    std::vector<Pixel2> out;
    for (const Vec3& p : points) out.push_back(px(p));
    return out;
  }
};

// A round length near a fifth of the view's width for the scale bar.
double bar_length(double width_m) {
  const double steps[] = {0.05, 0.1, 0.2, 0.25, 0.5, 1, 2, 2.5, 5, 10, 20, 50};
  double best = steps[0];
  for (const double s : steps)
    if (s <= width_m / 4) best = s;
  return best;
}

// The view drawn on its own raster (what lies outside it is cut off).
Raster draw_view(const View& v, const SimulatedCycle& c, const CellPictureOptions& o, const char* title) {
  Raster img(v.w, v.h);
  const Scenario& sc = c.scenario();
  const CycleReport& r = c.report();
  const double t = c.time();
  const Engine& engine = c.engine();
  img.fill_hull(v.px(engine.surveilled_space().vertices()), kSpace, 1);
  img.outline_hull(v.px(ConvexPolytope::box(sc.cell.clip_box).vertices()), kGrey);
  img.outline_hull(v.px(engine.surveilled_space().vertices()), kSpaceEdge);
  for (const FusedObject& k : r.known_volumes) img.fill_hull(v.px(k.polytope.vertices()), kOrange, 0.15);
  for (const SceneObject& obj : sc.cell.objects) {
    for (const PlacedShape& s : obj.primitives(t)) {
      const Aabb b = s.shape.bounds();
      std::vector<Vec3> corners;
      for (int k = 0; k < 8; ++k)
        corners.push_back(s.X_WP * Vec3{(k & 1) ? b.max.x : b.min.x, (k & 2) ? b.max.y : b.min.y, (k & 4) ? b.max.z : b.min.z});
      img.outline_hull(v.px(corners), kGreen);
    }
  }
  for (size_t j = 0; j < r.fused_objects.size(); ++j) {
    const ObjectClass cls = j < c.classes().size() ? c.classes()[j] : ObjectClass::unknown;
    if (cls == ObjectClass::robot_piece) continue;  // the robot itself
    img.fill_hull(v.px(r.fused_objects[j].polytope.vertices()), class_colour(cls), 0.45);
  }
  // Zones are configuration-major: the first ones are q_now's.
  const size_t zones_now = r.safety_zones.size() / (1 + (sc.robot ? sc.robot->lookahead.count : 0));
  for (size_t z = 0; z < r.safety_zones.size(); ++z)
    img.outline_hull(v.px(r.safety_zones[z].vertices()), z < zones_now ? kBlue : kPaleBlue);
  for (const Sensor& s : sc.cell.sensors) {
    img.dot(v.px(s.origin_W()), kBlack, 5);
    const Pixel2 p = v.px(s.origin_W());
    const int tw = Raster::text_width(s.name());
    const int tx = p.first + 8 + tw < v.w ? static_cast<int>(p.first) + 8 : static_cast<int>(p.first) - 8 - tw;
    img.text(tx, static_cast<int>(p.second) - 4, s.name(), kBlack, 2);
  }
  if (o.marked_object >= 0 && o.marked_object < static_cast<int>(r.fused_objects.size())) {
    const auto pts = v.px(r.fused_objects[static_cast<size_t>(o.marked_object)].polytope.vertices());
    img.outline_hull(pts, kMark);
    double x = 0, y = 1e30;
    for (const auto& [px, py] : pts) x = std::max(x, px), y = std::min(y, py);
    img.text(static_cast<int>(x) + 4, static_cast<int>(y) - 12, "object " + std::to_string(o.marked_object), kMark, 2);
  }
  if (r.collision) img.dot(v.px(r.closest_point_zone), class_colour(ObjectClass::true_object), 7);
  // Title and scale bar.
  img.text(v.x0 + 6, v.y0 + 6, title, kBlack, 2);
  const double bar = bar_length(v.area.size().x);
  const int bx = v.x0 + 10, by = v.y0 + v.h - 14, bw = static_cast<int>(std::lround(bar * v.scale));
  img.rect(bx, by, bx + bw, by + 3, kBlack);
  img.rect(bx, by - 4, bx + 1, by + 3, kBlack);
  img.rect(bx + bw - 1, by - 4, bx + bw, by + 3, kBlack);
  img.text(bx + bw + 6, by - 4, metres_text(bar), kBlack, 2);
  // The frame around the view.
  img.line({v.x0, v.y0}, {v.x0 + v.w - 1, v.y0}, kGrey);
  img.line({v.x0, v.y0 + v.h - 1}, {v.x0 + v.w - 1, v.y0 + v.h - 1}, kGrey);
  return img;
}

}  // namespace

Rgb class_colour(ObjectClass c) {
  switch (c) {
    case ObjectClass::true_object: return {220, 40, 40};
    case ObjectClass::pseudo: return {150, 60, 200};
    case ObjectClass::robot_adjacent: return {150, 90, 40};
    case ObjectClass::robot_piece: return {160, 160, 160};
    case ObjectClass::unknown: return {230, 90, 120};
  }
  return {0, 0, 0};
}

Raster draw_cell(const SimulatedCycle& c, const CellPictureOptions& o) {
  const Scenario& sc = c.scenario();
  Aabb area = sc.cell.clip_box;
  for (const Sensor& s : sc.cell.sensors) area.extend(s.origin_W());
  area = area.inflated(0.3);
  const Vec3 size = area.size();
  // Both views share the x axis and the scale; the longer of width and top-view height is `size`.
  const double scale = o.size / std::max(size.x, size.y);
  View top{area, 1, scale, 0, 0, static_cast<int>(size.x * scale) + 1, static_cast<int>(size.y * scale) + 1};
  View side{area, 2, scale, 0, 0, top.w, static_cast<int>(size.z * scale) + 1};
  struct Entry {
    Rgb colour;
    const char* words;
    bool outline;
  };
  const Entry legend[] = {
      {kSpace, "surveilled space s", false},
      {kSpaceEdge, "edge of s", true},
      {kGrey, "clip box", true},
      {kBlack, "sensor", false},
      {kGreen, "true object (simulation)", true},
      {class_colour(ObjectClass::true_object), "fused: holds a true object", false},
      {class_colour(ObjectClass::pseudo), "fused: pseudo-object", false},
      {class_colour(ObjectClass::robot_adjacent), "fused: robot-adjacent leftover", false},
      {class_colour(ObjectClass::unknown), "fused: no ground truth", false},
      {kOrange, "known volume (robot)", false},
      {kBlue, "safety zone now", true},
      {kPaleBlue, "safety zone lookahead", true},
      {kMark, "marked: the explained object", true},
  };
  int legend_w = 0;
  for (const Entry& e : legend) legend_w = std::max(legend_w, Raster::text_width(e.words) + 40);
  const int row = 20;
  const int height = std::max(top.h + side.h, 10 + row * static_cast<int>(std::size(legend)));
  Raster img(top.w + legend_w + 10, height);
  img.paste(draw_view(top, c, o, "top view: x right, y up"), 0, 0);
  img.paste(draw_view(side, c, o, "side view: x right, z up"), 0, top.h);
  int y = 10;
  const int lx = top.w + 10;
  for (const Entry& e : legend) {
    if (e.outline) {
      img.line({lx, y}, {lx + 20, y}, e.colour);
      img.line({lx, y + 10}, {lx + 20, y + 10}, e.colour);
      img.line({lx, y}, {lx, y + 10}, e.colour);
      img.line({lx + 20, y}, {lx + 20, y + 10}, e.colour);
    } else {
      img.rect(lx, y, lx + 20, y + 10, e.colour, e.colour == kSpace ? 1 : 0.7);
    }
    img.text(lx + 28, y, e.words, kBlack, 2);
    y += row;
  }
  return img;
}

}  // namespace cellwatch::tools
