#include "engine/object_attribution.h"

#include <algorithm>
#include <cmath>

#include "kernels/shadow_interval.h"

namespace cellwatch {

const char* to_string(SegmentKind k) {
  switch (k) {
    case SegmentKind::surface: return "surface";
    case SegmentKind::boundary_band: return "boundary_band";
    case SegmentKind::near_known: return "near_known";
    case SegmentKind::object_at_known: return "object_at_known";
    case SegmentKind::known: return "known";
    case SegmentKind::no_reading: return "no_reading";
    case SegmentKind::beyond_range: return "beyond_range";
    case SegmentKind::nearer_than_min: return "nearer_than_min";
    case SegmentKind::in_front_of_box: return "in_front_of_box";
    case SegmentKind::not_intersected: return "not_intersected";
  }
  return "unknown";
}

bool is_hidden(SegmentKind k) {
  return k == SegmentKind::no_reading || k == SegmentKind::beyond_range || k == SegmentKind::nearer_than_min ||
         k == SegmentKind::in_front_of_box;
}

SegmentKind hidden_kind(const SegmentExplanation& e) {
  const int counts[] = {e.no_reading, e.beyond_range, e.nearer_than_min, e.in_front};
  const SegmentKind kinds[] = {SegmentKind::no_reading, SegmentKind::beyond_range, SegmentKind::nearer_than_min,
                               SegmentKind::in_front_of_box};
  return kinds[std::max_element(std::begin(counts), std::end(counts)) - std::begin(counts)];
}

void ObjectAttribution::explain(const FusedObject& object, std::span<const SensorView> views,
                                std::vector<SegmentExplanation>& out) const {
  out.clear();
  constexpr auto kSurface = static_cast<std::uint8_t>(PixelClass::kSurface);
  constexpr auto kHidden = static_cast<std::uint8_t>(PixelClass::kHidden);
  for (size_t i = 0; i < views.size(); ++i) {
    const SensorView& v = views[i];
    SegmentExplanation& e = out.emplace_back();
    e.sensor = static_cast<int>(i);
    const int h = i < object.tuple.size() ? object.tuple[i] : -1;
    if (h < 0 || h >= static_cast<int>(v.hulls.size()) || !v.sensor) continue;
    e.segment = h;
    const ShadowHull& hull = v.hulls[static_cast<size_t>(h)];
    const int w = v.sensor->width(), rows = v.sensor->height();
    const float lo = static_cast<float>(v.sensor->min_range()), hi = static_cast<float>(v.sensor->max_range());
    const std::int32_t label = h + 1;
    const auto known_label = [&](size_t q) {
      const std::int32_t l = v.labels[q] - 1;
      return l >= 0 && l < static_cast<std::int32_t>(v.hulls.size()) && v.hulls[static_cast<size_t>(l)].link >= 0;
    };
    if (v.labels.size() != static_cast<size_t>(w) * rows || v.depth.size() != v.labels.size() ||
        v.classes.size() != v.labels.size() || v.t_near.size() != v.labels.size() || v.t_far.size() != v.labels.size() ||
        v.near.size() != v.labels.size())
      continue;
    bool hidden = false;
    const bool with_known = v.virtual_near.size() == v.labels.size();
    e.u_min = w;
    e.v_min = rows;
    // Only the segment's pixel box holds its label (the whole image when the box is not known).
    const bool boxed = hull.x_max >= hull.x_min;
    const int x0 = boxed ? std::max(0, hull.x_min) : 0, x1 = boxed ? std::min(w - 1, hull.x_max) : w - 1;
    const int y0 = boxed ? std::max(0, hull.y_min) : 0, y1 = boxed ? std::min(rows - 1, hull.y_max) : rows - 1;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const size_t p = static_cast<size_t>(y) * w + x;
        if (v.labels[p] != label) continue;
        ++e.pixels;
        hidden = hidden || v.near[p] == 0;
        e.u_min = std::min(e.u_min, x);
        e.u_max = std::max(e.u_max, x);
        e.v_min = std::min(e.v_min, y);
        e.v_max = std::max(e.v_max, y);
        const float d = v.depth[p];
        if (!(d > 0 && d < INFINITY)) ++e.no_reading;
        else if (d > hi) ++e.beyond_range;
        else if (d < lo) ++e.nearer_than_min;
        else if (v.classes[p] == kHidden) ++e.in_front;
        else if (v.classes[p] == kSurface &&
                 v.t_far[p] - v.t_near[p] < config_.band_margins * (v.noise_margin + v.noise_margin_per_m * v.t_near[p]))
          ++e.boundary;
        else if (v.classes[p] == kSurface) ++e.surface;
        else ++e.beyond_box;
        if (hull.link < 0) {
          e.known_contacts += (x > 0 && known_label(p - 1)) + (x + 1 < w && known_label(p + 1)) +
                              (y > 0 && known_label(p - w)) + (y + 1 < rows && known_label(p + w));
          if (with_known && v.virtual_near[p] < INFINITY) {
            ++e.on_known;
            // A hidden ray (near 0) is no measurement of the body.
            e.unmatched += v.near[p] > 0 && v.virtual_near[p] - v.near[p] <= config_.unmatched_jump;
          }
        }
      }
    if (e.pixels == 0) {
      e.u_min = e.v_min = 0;
      continue;
    }
    e.at_border = e.u_min == 0 || e.v_min == 0 || e.u_max == w - 1 || e.v_max == rows - 1;
    if (hull.link >= 0) {
      e.kind = SegmentKind::known;
    } else if (hidden) {
      e.kind = hidden_kind(e);
    } else if (e.boundary > 0 && 2 * e.boundary >= e.surface + e.boundary) {
      e.kind = SegmentKind::boundary_band;  // also beside a known body: the layer is what matters
    } else {
      e.kind = e.known_contacts == 0          ? SegmentKind::surface
               : 2 * e.unmatched > e.pixels ? SegmentKind::near_known
                                            : SegmentKind::object_at_known;
    }
  }
}

}  // namespace cellwatch
