#include "kernels/degenerate_hull.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cellwatch {

namespace {

// Inputs thinner than this fraction of their length may defeat a 3-D hull's precision checks;
// they get the (tight, conservative) prism instead of a failure.
constexpr double kNearlyFlat = 1e-3;

Vec3 any_perpendicular(const Vec3& d) {
  const Vec3 a = std::fabs(d.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return normalized(cross(d, a));
}

HullFrame fit_frame(std::span<const Vec3> points, double thickness) {
  HullFrame f;
  f.origin = points[0];
  double best = 0;
  Vec3 far = f.origin;
  for (const Vec3& p : points) {
    const double d = squared_norm(p - f.origin);
    if (d > best) best = d, far = p;
  }
  if (std::sqrt(best) < 0.5 * thickness) {
    f.e[0] = {1, 0, 0}, f.e[1] = {0, 1, 0}, f.e[2] = {0, 0, 1};
    return f;
  }
  f.length = std::sqrt(best);
  f.e[0] = (far - f.origin) / f.length;
  best = 0;
  Vec3 off{};
  for (const Vec3& p : points) {
    const Vec3 r = p - f.origin;
    const Vec3 perp = r - dot(r, f.e[0]) * f.e[0];
    const double d = squared_norm(perp);
    if (d > best) best = d, off = perp;
  }
  if (std::sqrt(best) < 0.5 * thickness) {
    f.rank = 1;
    f.e[1] = any_perpendicular(f.e[0]);
  } else {
    f.rank = 2;
    f.e[1] = normalized(off);
  }
  f.e[1] = normalized(f.e[1] - dot(f.e[1], f.e[0]) * f.e[0]);
  f.e[2] = cross(f.e[0], f.e[1]);
  if (f.rank == 2) {
    double lo = Aabb::kInf, hi = -Aabb::kInf;
    for (const Vec3& p : points) {
      const double z = dot(p - f.origin, f.e[2]);
      lo = std::min(lo, z), hi = std::max(hi, z);
    }
    f.thickness = hi - lo;
    if (f.thickness >= thickness) f.rank = 3;
  }
  return f;
}

// Degenerate input: the prism over the points' 2-d hull in the frame's (e0, e1) plane (a rectangle
// of their extents for rank < 2), spanning their extent along e2; every axis the points do not
// span is grown by `thickness` on both sides. Offsets get a round-off margin for the frame change
// so that every input point satisfies every plane.
void thickened_hull(std::span<const Vec3> points, const HullFrame& f, double thickness, DegenerateHullScratch& s,
                    ConvexPolytope& out) {
  double lo[3], hi[3], scale = 0;
  for (int k = 0; k < 3; ++k) lo[k] = Aabb::kInf, hi[k] = -Aabb::kInf;
  for (const Vec3& p : points) {
    const Vec3 r = p - f.origin;
    for (int k = 0; k < 3; ++k) {
      const double c = dot(r, f.e[k]);
      lo[k] = std::min(lo[k], c), hi[k] = std::max(hi[k], c);
    }
    scale = std::max({scale, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  }
  for (int k = f.rank; k < 3; ++k) lo[k] -= thickness, hi[k] += thickness;
  const double margin = 16 * std::numeric_limits<double>::epsilon() * (scale + hi[0] - lo[0]);

  std::vector<Point2>& poly = s.poly;
  poly.clear();
  if (f.rank == 2) {
    s.plane_points.clear();
    for (const Vec3& p : points) {
      const Vec3 r = p - f.origin;
      s.plane_points.push_back({dot(r, f.e[0]), dot(r, f.e[1])});
    }
    convex_hull_2d(s.plane_points, s.hull);
    if (s.hull.size() >= 3)
      for (const int i : s.hull) poly.push_back(s.plane_points[i]);
  }
  if (poly.size() < 3) {
    poly.assign({{lo[0], lo[1]}, {hi[0], lo[1]}, {hi[0], hi[1]}, {lo[0], hi[1]}});
  }

  const int m = static_cast<int>(poly.size());
  out.clear();
  out.reserve(2 * m, m + 2, 6 * m);
  for (int level = 0; level < 2; ++level) {
    const double z = level == 0 ? lo[2] : hi[2];
    for (const Point2& q : poly) out.add_vertex(f.origin + q.x * f.e[0] + q.y * f.e[1] + z * f.e[2]);
  }
  const auto v = out.vertices();
  auto add = [&](const Vec3& n) {
    double offset = -Aabb::kInf;
    for (int i : s.face) offset = std::max(offset, dot(n, v[i]));
    out.add_face(s.face, Plane{n, offset + margin});
  };
  s.face.clear();
  for (int i = m; i-- > 0;) s.face.push_back(i);  // bottom, counter-clockwise seen from -e2
  add(-f.e[2]);
  s.face.clear();
  for (int i = 0; i < m; ++i) s.face.push_back(m + i);
  add(f.e[2]);
  for (int i = 0; i < m; ++i) {
    const int j = (i + 1) % m;
    const Vec3 edge = (poly[j].x - poly[i].x) * f.e[0] + (poly[j].y - poly[i].y) * f.e[1];
    s.face.assign({i, j, m + j, m + i});
    add(normalized(cross(edge, f.e[2])));
  }
}

}  // namespace

bool decide_without_3d_hull(std::span<const Vec3> points, const HullOptions& options, DegenerateHullScratch& scratch,
                            ConvexPolytope& out, HullStatus& status, HullFrame& frame) {
  if (points.empty()) {
    out.clear();
    status = HullStatus::empty_input;
    return true;
  }
  for (const Vec3& p : points) {
    if (!(std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate && std::fabs(p.z) <= kMaxCoordinate)) {
      out.clear();
      status = HullStatus::invalid_input;  // NaN, infinite, or so large that products overflow
      return true;
    }
  }
  const double thickness = std::max(options.thickness, 0.0);
  frame = fit_frame(points, thickness);
  if (frame.rank < 3 || points.size() < 4) {
    thickened_hull(points, frame, thickness, scratch, out);
    status = HullStatus::thickened;
    return true;
  }
  return false;
}

HullStatus nearly_flat_or_failed(std::span<const Vec3> points, const HullFrame& frame, const HullOptions& options,
                                 DegenerateHullScratch& scratch, ConvexPolytope& out) {
  if (frame.thickness <= kNearlyFlat * frame.length) {
    HullFrame flat = frame;
    flat.rank = 2;
    thickened_hull(points, flat, std::max(options.thickness, 0.0), scratch, out);
    return HullStatus::thickened;
  }
  out.clear();
  return HullStatus::failed;
}

}  // namespace cellwatch
