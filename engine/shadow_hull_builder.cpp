#include "engine/shadow_hull_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cellwatch {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Range interval [t_in, t_out] (t >= 0) of the ray o + t d inside `box`; false when it misses.
bool ray_box(const Vec3& o, const Vec3& d, const Aabb& box, double& t_in, double& t_out) {
  t_in = 0;
  t_out = kInf;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) {
      if (o[a] < box.min[a] || o[a] > box.max[a]) return false;
      continue;
    }
    double t0 = (box.min[a] - o[a]) / d[a], t1 = (box.max[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  return t_in <= t_out;
}

double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

}  // namespace

ShadowHullBuilder::ShadowHullBuilder(const Sensor& sensor, const Aabb& clip_box, const Config& config)
    : sensor_(sensor), clip_box_(clip_box), config_(config) {
  const int w = sensor.width(), h = sensor.height();
  corner_columns_ = w + 1;
  const size_t corners = static_cast<size_t>(w + 1) * (h + 1);
  corner_dir_S_.resize(corners);
  corner_factor_.resize(corners);
  corner_exit_depth_.resize(corners);
  const Vec3 o = sensor.origin_W();
  for (int j = 0; j <= h; ++j) {
    for (int i = 0; i <= w; ++i) {
      const size_t k = static_cast<size_t>(j) * corner_columns_ + i;
      corner_dir_S_[k] = sensor.ray_S(i - 0.5, j - 0.5);
      corner_factor_[k] = sensor.range_factor(i - 0.5, j - 0.5);
      double t_in, t_out;
      const bool hit = ray_box(o, sensor.X_WS().rotate(corner_dir_S_[k]), clip_box, t_in, t_out);
      corner_exit_depth_[k] = hit ? t_out / corner_factor_[k] : std::numeric_limits<double>::quiet_NaN();
    }
  }
  box_polytope_ = ConvexPolytope::box(clip_box);
  back_facing_.resize(box_polytope_.face_count());
  // Rays leave the box through the faces whose inner side holds the optical centre (all of them
  // when the centre is inside). A centre on a face's plane counts as inside: more far points.
  for (int f = 0; f < box_polytope_.face_count(); ++f)
    back_facing_[f] = box_polytope_.plane(f).signed_distance(o) <= 1e-9;
}

HullStatus ShadowHullBuilder::build(const std::int32_t* labels, const float* near_depth, std::int32_t label,
                                    const PixelBox& box, ConvexPolytope& out) {
  const int w = sensor_.width();
  const int bw = box.u1 - box.u0 + 1, bh = box.v1 - box.v0 + 1;
  points_.clear();
  if (bw <= 0 || bh <= 0) return hull_of_points(out);
  const int cw = bw + 1;  // corners per row of the segment box
  corner_depth_.assign(static_cast<size_t>(cw) * (bh + 1), kInf);

  // Smallest depth value per footprint corner over the segment pixels sharing it.
  bool origin_point = false;
  for (int v = box.v0; v <= box.v1; ++v) {
    for (int u = box.u0; u <= box.u1; ++u) {
      const size_t p = static_cast<size_t>(v) * w + u;
      if (labels[p] != label) continue;
      const double depth = std::max(0.0, static_cast<double>(near_depth[p]));
      origin_point = origin_point || depth == 0;
      const size_t c = static_cast<size_t>(v - box.v0) * cw + (u - box.u0);
      for (const size_t k : {c, c + 1, c + cw, c + cw + 1}) corner_depth_[k] = std::min(corner_depth_[k], depth);
    }
  }

  box_ = box;
  box_corner_columns_ = cw;
  keep_.assign(corner_depth_.size(), 0);
  near_S_.resize(corner_depth_.size());
  near_before_reduction_ = 0;
  for (int j = 0; j <= bh; ++j) {
    for (int i = 0; i <= bw; ++i) {
      const size_t local = static_cast<size_t>(j) * cw + i;
      // Depth 0 puts the corner at the optical centre: one point stands for all of them.
      if (!(corner_depth_[local] > 0 && corner_depth_[local] < kInf)) continue;
      const size_t k = static_cast<size_t>(box.v0 + j) * corner_columns_ + (box.u0 + i);
      near_S_[local] = corner_dir_S_[k] * (corner_depth_[local] * corner_factor_[k]);
      keep_[local] = 1;
      ++near_before_reduction_;
    }
  }
  if (config_.reduce_points) {
    for (int j = 0; j <= bh; ++j) reduce_line(true, j, bw);
    for (int i = 0; i <= bw; ++i) reduce_line(false, i, bh);
  }

  const Pose& X_WS = sensor_.X_WS();
  for (size_t local = 0; local < keep_.size(); ++local)
    if (keep_[local]) points_.push_back(X_WS * near_S_[local]);
  if (origin_point) points_.push_back(sensor_.origin_W());
  add_far_points(box, labels, label);
  return hull_of_points(out);
}

HullStatus ShadowHullBuilder::hull_of_points(ConvexPolytope& out) {
  const HullStatus status = hull_.build(points_, out);
  if (status != HullStatus::failed) return status;
  // The own hull is exact in its decisions and has not failed in the property suites; should it
  // ever, qhull (which allocates) keeps the cycle safe rather than unsafe.
  ++qhull_fallbacks_;
  return convex_hull(points_, out);
}

bool ShadowHullBuilder::removable(size_t local) const {
  const int i = static_cast<int>(local % box_corner_columns_), j = static_cast<int>(local / box_corner_columns_);
  const double exit = corner_exit_depth_[static_cast<size_t>(box_.v0 + j) * corner_columns_ + (box_.u0 + i)];
  return corner_depth_[local] <= exit;  // false for NaN: the ray misses the box
}

void ShadowHullBuilder::reduce_line(bool along_rows, int fixed, int count) {
  // 2D coordinates in the line's plane through the optical centre: (x_S, z_S) for a row of corners,
  // (y_S, z_S) for a column; that plane projects one-to-one onto those axes.
  auto coords = [&](size_t local, double& a, double& z) {
    const Vec3& p = near_S_[local];
    a = along_rows ? p.x : p.y;
    z = p.z;
  };
  chain_.clear();
  for (int s = 0; s <= count; ++s) {
    const size_t c = along_rows ? static_cast<size_t>(fixed) * box_corner_columns_ + s
                                : static_cast<size_t>(s) * box_corner_columns_ + fixed;
    if (!keep_[c]) continue;
    while (chain_.size() >= 2) {
      const size_t b = chain_.back(), a = chain_[chain_.size() - 2];
      if (!removable(b)) break;
      double ax, az, bx, bz, cx, cz;
      coords(a, ax, az);
      coords(b, bx, bz);
      coords(c, cx, cz);
      const double s_b = cross2(cx - ax, cz - az, bx - ax, bz - az);
      const double s_o = cross2(cx - ax, cz - az, -ax, -az);
      if (s_o == 0) break;
      // b lies behind the chord a-c (away from the centre), or within epsilon in front of it
      // (compared squared: no square root per test).
      const double ahead = s_o > 0 ? s_b : -s_b;
      const double eps = config_.reduction_epsilon;
      if (ahead > 0 && ahead * ahead > eps * eps * ((cx - ax) * (cx - ax) + (cz - az) * (cz - az))) break;
      keep_[b] = 0;
      chain_.pop_back();
    }
    chain_.push_back(c);
  }
}

void ShadowHullBuilder::add_far_points(const PixelBox& box, const std::int32_t* labels, std::int32_t label) {
  // 2D convex hull (monotone chain) of the footprint corners of each row's outermost pixels.
  const int w = sensor_.width();
  footprint_x_.clear();
  footprint_y_.clear();
  for (int v = box.v0; v <= box.v1; ++v) {
    int lo = -1, hi = -1;
    for (int u = box.u0; u <= box.u1; ++u) {
      if (labels[static_cast<size_t>(v) * w + u] != label) continue;
      if (lo < 0) lo = u;
      hi = u;
    }
    if (lo < 0) continue;
    for (const double x : {lo - 0.5, hi + 0.5}) {
      for (const double y : {v - 0.5, v + 0.5}) {
        footprint_x_.push_back(x);
        footprint_y_.push_back(y);
      }
    }
  }
  const int n = static_cast<int>(footprint_x_.size());
  hull2d_.resize(n);
  for (int k = 0; k < n; ++k) hull2d_[k] = k;
  std::sort(hull2d_.begin(), hull2d_.end(), [&](int a, int b) {
    return footprint_x_[a] < footprint_x_[b] || (footprint_x_[a] == footprint_x_[b] && footprint_y_[a] < footprint_y_[b]);
  });
  auto turn = [&](int o, int a, int b) {
    return cross2(footprint_x_[a] - footprint_x_[o], footprint_y_[a] - footprint_y_[o], footprint_x_[b] - footprint_x_[o],
                  footprint_y_[b] - footprint_y_[o]);
  };
  chain_.clear();
  for (int pass = 0; pass < 2; ++pass) {  // lower then upper chain
    const size_t start = chain_.size();
    for (int s = 0; s < n; ++s) {
      const int k = hull2d_[pass == 0 ? s : n - 1 - s];
      while (chain_.size() >= start + 2 && turn(static_cast<int>(chain_[chain_.size() - 2]), static_cast<int>(chain_.back()), k) <= 0)
        chain_.pop_back();
      chain_.push_back(static_cast<size_t>(k));
    }
    chain_.pop_back();  // the last point starts the other chain
  }

  // Cone over that polygon, clipped to the box; the vertices of its back-facing box faces bound
  // every exit point.
  cone_box_ = box_polytope_;
  const int m = static_cast<int>(chain_.size());
  double mx = 0, my = 0;
  for (const size_t k : chain_) {
    mx += footprint_x_[k] / m;
    my += footprint_y_[k] / m;
  }
  const Vec3 inner = sensor_.ray_S(mx, my);
  const Pose& X_WS = sensor_.X_WS();
  bool nonempty = m >= 3;
  for (int e = 0; e < m && nonempty; ++e) {
    const size_t a = chain_[e], b = chain_[(e + 1) % m];
    Vec3 n_S = cross(sensor_.ray_S(footprint_x_[a], footprint_y_[a]), sensor_.ray_S(footprint_x_[b], footprint_y_[b]));
    if (dot(n_S, inner) > 0) n_S = -n_S;
    const Vec3 n_W = normalized(X_WS.rotate(n_S));
    nonempty = clipper_.clip(cone_box_, Plane{n_W, dot(n_W, sensor_.origin_W())});
  }
  const ConvexPolytope& source = nonempty ? cone_box_ : box_polytope_;  // fallback: the whole far side
  far_mark_.assign(source.vertices().size(), 0);
  for (int f = 0; f < source.face_count(); ++f) {
    const Plane& pl = source.plane(f);
    bool far = false;
    for (int k = 0; k < box_polytope_.face_count() && !far; ++k) {
      const Plane& bp = box_polytope_.plane(k);
      far = back_facing_[k] && dot(pl.normal, bp.normal) > 1 - 1e-12 && std::fabs(pl.offset - bp.offset) < 1e-9;
    }
    if (!far) continue;
    for (const int v : source.face(f)) {
      if (far_mark_[v]) continue;
      far_mark_[v] = 1;
      points_.push_back(source.vertices()[v]);
    }
  }
}

}  // namespace cellwatch
