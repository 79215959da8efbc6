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

// keep_ bits per corner of the segment box: a near point, and one the reduction may drop (its ray
// meets the box and the point lies at or before the exit).
constexpr unsigned char kKept = 1, kRemovable = 2;

// Cone side planes are pushed out by this much (metres): far points err outwards.
constexpr double kConeSlack = 1e-9;

// Sutherland-Hodgman step: the part of convex polygon `in` (on the box face plane x[axis] = value)
// with n.p <= d. Cut points are computed from the kept endpoint, so an edge shared by two faces
// gives the same point for both, and put back on the face plane exactly.
void clip_polygon(const std::vector<Vec3>& in, const Plane& pl, int axis, double value, std::vector<Vec3>& out) {
  out.clear();
  const size_t n = in.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = in[i];
    const Vec3& q = in[(i + 1) % n];
    const double sp = pl.signed_distance(p), sq = pl.signed_distance(q);
    if (sp <= 0) out.push_back(p);
    if ((sp <= 0) == (sq <= 0)) continue;
    const Vec3& keep = sp <= 0 ? p : q;
    const Vec3& drop = sp <= 0 ? q : p;
    const double sk = std::min(sp, sq), sd = std::max(sp, sq);
    Vec3 x = keep + (drop - keep) * (sk / (sk - sd));
    x[axis] = value;
    out.push_back(x);
  }
}

int block_side(const ShadowHullBuilder::Config& c, int width) {
  if (c.block > 0) return c.block;
  if (c.auto_block_columns <= 0) return 1;
  return std::max(1, static_cast<int>(std::lround(static_cast<double>(width) / c.auto_block_columns)));
}

}  // namespace

ShadowHullBuilder::ShadowHullBuilder(const Sensor& sensor, const Aabb& clip_box, const Config& config)
    : sensor_(sensor), clip_box_(clip_box), config_(config), block_(block_side(config, sensor.width())) {
  const int w = sensor.width(), h = sensor.height(), k = block_;
  const int columns = (w + k - 1) / k, rows = (h + k - 1) / k;
  corner_columns_ = columns + 1;
  const size_t corners = static_cast<size_t>(columns + 1) * (rows + 1);
  auto rays = std::make_shared<CornerRays>();
  CornerRays& r = *rays;
  r.dir_S.resize(corners);
  r.factor.resize(corners);
  r.exit_depth.resize(corners);
  r.t.resize(corners);
  r.s.resize(corners);
  r.z_factor.resize(corners);
  const Vec3 o = sensor.origin_W();
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= columns; ++i) {
      const size_t c = static_cast<size_t>(j) * corner_columns_ + i;
      const double x = std::min(i * k, w) - 0.5, y = std::min(j * k, h) - 0.5;
      r.dir_S[c] = sensor.ray_S(x, y);
      r.factor[c] = sensor.range_factor(x, y);
      double t_in, t_out;
      const bool hit = ray_box(o, sensor.X_WS().rotate(r.dir_S[c]), clip_box, t_in, t_out);
      r.exit_depth[c] = hit ? t_out / r.factor[c] : std::numeric_limits<double>::quiet_NaN();
      // Pinhole rays have z > 0 (Sensor::ray_S).
      r.t[c] = r.dir_S[c].x / r.dir_S[c].z;
      r.s[c] = r.dir_S[c].y / r.dir_S[c].z;
      r.z_factor[c] = r.factor[c] * r.dir_S[c].z;
    }
  }
  min_z_factor_ = *std::min_element(r.z_factor.begin(), r.z_factor.end());
  // The reduction's chord test needs the abscissae increasing along rows and columns (positive
  // focal lengths); otherwise every near point is kept.
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= columns; ++i) {
      const size_t c = static_cast<size_t>(j) * corner_columns_ + i;
      if (i > 0 && !(r.t[c] > r.t[c - 1])) monotone_abscissae_ = false;
      if (j > 0 && !(r.s[c] > r.s[c - corner_columns_])) monotone_abscissae_ = false;
    }
  corners_ = std::move(rays);
  box_polytope_ = ConvexPolytope::box(clip_box);
  back_facing_.resize(box_polytope_.face_count());
  // Rays leave the box through the faces whose inner side holds the optical centre (all of them
  // when the centre is inside). A centre on a face's plane counts as inside: more far points.
  for (int f = 0; f < box_polytope_.face_count(); ++f)
    back_facing_[f] = box_polytope_.plane(f).signed_distance(o) <= 1e-9;
}

bool ShadowHullBuilder::pool(std::span<const PixelRun> runs, const float* near_depth, const PixelBox& box) {
  const int w = sensor_.width(), k = block_;
  const int bw = box_.u1 - box_.u0 + 1;
  block_depth_.assign(static_cast<size_t>(bw) * (box_.v1 - box_.v0 + 1), kInf);
  row_lo_.assign(static_cast<size_t>(box.v1 - box.v0 + 1), -1);
  row_hi_.assign(row_lo_.size(), -1);
  for (const PixelRun& run : runs) {
    const float* depth = near_depth + static_cast<size_t>(run.y) * w;
    double* blocks = block_depth_.data() + static_cast<size_t>(run.y / k - box_.v0) * bw - box_.u0;
    for (int b = run.x0 / k; b <= run.x1 / k; ++b) {
      double m = blocks[b];
      for (int u = std::max(run.x0, b * k), end = std::min(run.x1, b * k + k - 1); u <= end; ++u) {
        const double d = depth[u];
        m = std::min(m, d > 0 ? d : 0.0);  // at or behind the centre (or NaN): from the centre
      }
      blocks[b] = m;
    }
    int& lo = row_lo_[static_cast<size_t>(run.y - box.v0)];
    int& hi = row_hi_[static_cast<size_t>(run.y - box.v0)];
    lo = lo < 0 ? run.x0 : std::min(lo, run.x0);
    hi = std::max(hi, run.x1);
  }
  bool origin_point = false;
  for (const double d : block_depth_) origin_point = origin_point || d == 0;
  return origin_point;
}

HullStatus ShadowHullBuilder::build(const std::int32_t* labels, const float* near_depth, std::int32_t label,
                                    const PixelBox& box, ConvexPolytope& out, double pull) {
  const int w = sensor_.width();
  runs_.clear();
  for (int v = box.v0; v <= box.v1; ++v) {
    const std::int32_t* row = labels + static_cast<size_t>(v) * w;
    for (int u = box.u0; u <= box.u1; ++u) {
      if (row[u] != label) continue;
      if (!runs_.empty() && runs_.back().y == v && runs_.back().x1 == u - 1) {
        runs_.back().x1 = u;
      } else {
        runs_.push_back({v, u, u});
      }
    }
  }
  return build(runs_, near_depth, box, out, pull);
}

HullStatus ShadowHullBuilder::build(std::span<const PixelRun> runs, const float* near_depth, const PixelBox& box,
                                    ConvexPolytope& out, double pull) {
  const int k = block_;
  points_.clear();
  if (box.u1 < box.u0 || box.v1 < box.v0) return hull_of_points(out);
  box_ = PixelBox{box.u0 / k, box.v0 / k, box.u1 / k, box.v1 / k};
  const int bw = box_.u1 - box_.u0 + 1, bh = box_.v1 - box_.v0 + 1;
  const int cw = bw + 1;  // block corners per row of the segment box
  box_corner_columns_ = cw;
  const bool origin_point = pool(runs, near_depth, box);

  // Smallest depth value per block corner over the (up to 4) blocks sharing it.
  corner_depth_.assign(static_cast<size_t>(cw) * (bh + 1), kInf);
  for (int j = 0; j < bh; ++j)
    for (int i = 0; i < bw; ++i) {
      const double d = block_depth_[static_cast<size_t>(j) * bw + i];
      if (d == kInf) continue;
      const size_t c = static_cast<size_t>(j) * cw + i;
      for (const size_t q : {c, c + 1, c + cw, c + cw + 1}) corner_depth_[q] = std::min(corner_depth_[q], d);
    }

  keep_.assign(corner_depth_.size(), 0);
  inv_z_.resize(corner_depth_.size());
  near_before_reduction_ = 0;
  double nearest = kInf;  // the nearest near point's depth value
  for (int j = 0; j <= bh; ++j) {
    const size_t row = static_cast<size_t>(box_.v0 + j) * corner_columns_ + box_.u0;
    for (int i = 0; i <= bw; ++i) {
      const size_t local = static_cast<size_t>(j) * cw + i;
      const double d = corner_depth_[local];
      // Depth 0 puts the corner at the optical centre: one point stands for all of them.
      if (!(d > 0 && d < kInf)) continue;
      const size_t c = row + i;
      inv_z_[local] = 1 / (d * corners_->z_factor[c]);
      keep_[local] = d <= corners_->exit_depth[c] ? kKept | kRemovable : kKept;  // false for NaN: misses
      nearest = std::min(nearest, d);
      ++near_before_reduction_;
    }
  }
  const bool reduce = config_.reduce_points && monotone_abscissae_;
  // Slack needs every near point farther than the pull from the optical centre.
  if (!reduce || !(pull > 0) || !(nearest > pull)) pull = 0;
  if (reduce) {
    const double slack_z = 0.5 * pull * min_z_factor_;
    for (int j = 0; j <= bh; ++j) reduce_line(true, j, bw, slack_z);
    for (int i = 0; i <= bw; ++i) reduce_line(false, i, bh, slack_z);
  }

  const Pose& X_WS = sensor_.X_WS();
  for (int j = 0; j <= bh; ++j) {
    const size_t row = static_cast<size_t>(box_.v0 + j) * corner_columns_ + box_.u0;
    for (int i = 0; i <= bw; ++i) {
      const size_t local = static_cast<size_t>(j) * cw + i;
      if (!keep_[local]) continue;
      const size_t c = row + i;
      points_.push_back(X_WS * (corners_->dir_S[c] * ((corner_depth_[local] - pull) * corners_->factor[c])));
    }
  }
  if (origin_point) points_.push_back(sensor_.origin_W());
  add_far_points(box);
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

void ShadowHullBuilder::reduce_line(bool along_rows, int fixed, int count, double slack_z) {
  // The abscissa t of the projective test: the rays' x/z along a row, y/z along a column (both
  // increasing, checked in the constructor).
  const std::vector<double>& abscissa = along_rows ? corners_->t : corners_->s;
  const size_t step = along_rows ? 1 : static_cast<size_t>(box_corner_columns_);
  const size_t global_step = along_rows ? 1 : static_cast<size_t>(corner_columns_);
  const size_t first = along_rows ? static_cast<size_t>(fixed) * box_corner_columns_ : static_cast<size_t>(fixed);
  const size_t global_first = along_rows ? static_cast<size_t>(box_.v0 + fixed) * corner_columns_ + box_.u0
                                         : static_cast<size_t>(box_.v0) * corner_columns_ + box_.u0 + fixed;
  const double eps = config_.reduction_epsilon;
  chain_.clear();  // positions s along the line
  for (size_t s = 0; s <= static_cast<size_t>(count); ++s) {
    const size_t c = first + s * step;
    if (!keep_[c]) continue;
    const double tc = abscissa[global_first + s * global_step], wc = inv_z_[c];
    while (chain_.size() >= 2) {
      const size_t sb = chain_.back(), sa = chain_[chain_.size() - 2];
      const size_t b = first + sb * step, a = first + sa * step;
      if (!(keep_[b] & kRemovable)) break;
      const double ta = abscissa[global_first + sa * global_step], tb = abscissa[global_first + sb * global_step];
      const double wa = inv_z_[a], wb = inv_z_[b];
      // The chord's w at b is W = A / D (linear in t); b is behind it, or at most eps nearer in
      // z, when 1 / W - 1 / wb <= eps, that is wb D - A <= eps A wb (D > 0, A > 0).
      const double D = tc - ta, A = wa * (tc - tb) + wc * (tb - ta);
      if (wb * D - A > eps * A * wb) break;
      keep_[b] = 0;
      chain_.pop_back();
    }
    chain_.push_back(s);
  }
  if (slack_z <= 0) return;
  // The chain's points within slack_z in front of a chord between points kept here: from each
  // kept point, the farthest chain point whose chord passes every point between within the slack
  // (each tested against the chord it ends up under, so the slack does not add up).
  const auto t_at = [&](size_t k) { return abscissa[global_first + chain_[k] * global_step]; };
  const auto w_at = [&](size_t k) { return inv_z_[first + chain_[k] * step]; };
  const auto within = [&](size_t i, size_t j) {
    const double ta = t_at(i), tc = t_at(j), wa = w_at(i), wc = w_at(j);
    for (size_t k = i + 1; k < j; ++k) {
      if (!(keep_[first + chain_[k] * step] & kRemovable)) return false;
      const double tb = t_at(k), wb = w_at(k);
      const double D = tc - ta, A = wa * (tc - tb) + wc * (tb - ta);
      if (wb * D - A > slack_z * A * wb) return false;
    }
    return true;
  };
  for (size_t i = 0; i + 1 < chain_.size();) {
    size_t j = i + 1;
    while (j + 1 < chain_.size() && within(i, j + 1)) ++j;
    for (size_t k = i + 1; k < j; ++k) keep_[first + chain_[k] * step] = 0;
    i = j;
  }
}

void ShadowHullBuilder::add_far_points(const PixelBox& box) {
  // The footprint's outline, two points per corner row (the extremes of the pixel rows above and
  // below it), comes sorted by (y, x): its 2-D hull is one linear monotone chain.
  footprint_.clear();
  const int rows = box.v1 - box.v0 + 1;
  for (int r = 0; r <= rows; ++r) {
    int lo = -1, hi = -1;
    for (const int q : {r - 1, r}) {
      if (q < 0 || q >= rows || row_lo_[q] < 0) continue;
      lo = lo < 0 ? row_lo_[q] : std::min(lo, row_lo_[q]);
      hi = std::max(hi, row_hi_[q]);
    }
    if (lo < 0) continue;
    const double y = box.v0 + r - 0.5;
    footprint_.push_back({lo - 0.5, y});
    footprint_.push_back({hi + 0.5, y});
  }
  convex_hull_2d_sorted(footprint_, hull2d_);

  // The cone over that polygon meets each back-facing box face in a convex polygon: the face's
  // rectangle clipped by the cone's side planes (pushed out by kConeSlack). Those polygons are
  // exactly the back-facing faces of (cone ∩ box), so their vertices bound every exit point; a
  // 2-D clip per face instead of a 3-D polytope clip.
  const int m = static_cast<int>(hull2d_.size());
  double mx = 0, my = 0;
  for (const int k : hull2d_) {
    mx += footprint_[k].x / m;
    my += footprint_[k].y / m;
  }
  const Vec3 inner = sensor_.ray_S(mx, my);
  const Pose& X_WS = sensor_.X_WS();
  const Vec3 o = sensor_.origin_W();
  cone_planes_.clear();
  for (int e = 0; e < m && m >= 3; ++e) {
    const Point2& a = footprint_[hull2d_[e]];
    const Point2& b = footprint_[hull2d_[(e + 1) % m]];
    Vec3 n_S = cross(sensor_.ray_S(a.x, a.y), sensor_.ray_S(b.x, b.y));
    if (dot(n_S, inner) > 0) n_S = -n_S;
    const Vec3 n_W = normalized(X_WS.rotate(n_S));
    cone_planes_.push_back(Plane{n_W, dot(n_W, o) + kConeSlack});
  }
  // A rectangle clipped by m half-planes has at most 4 + m vertices; both buffers take turns.
  polygon_.reserve(4 + cone_planes_.size());
  polygon_out_.reserve(4 + cone_planes_.size());
  const size_t first = points_.size();
  bool any = false;
  for (int f = 0; f < box_polytope_.face_count() && m >= 3; ++f) {
    if (!back_facing_[f]) continue;
    const Plane& face_plane = box_polytope_.plane(f);
    const int axis = std::fabs(face_plane.normal.x) > 0.5 ? 0 : std::fabs(face_plane.normal.y) > 0.5 ? 1 : 2;
    const double value = face_plane.offset * face_plane.normal[axis];
    polygon_.clear();
    for (const int v : box_polytope_.face(f)) polygon_.push_back(box_polytope_.vertices()[v]);
    for (const Plane& pl : cone_planes_) {
      if (polygon_.empty()) break;
      clip_polygon(polygon_, pl, axis, value, polygon_out_);
      polygon_.swap(polygon_out_);
    }
    for (const Vec3& p : polygon_) {
      any = true;
      if (std::find(points_.begin() + static_cast<std::ptrdiff_t>(first), points_.end(), p) == points_.end())
        points_.push_back(p);
    }
  }
  if (any) return;
  // The cone misses the box (or the outline is degenerate): the whole far side.
  far_mark_.assign(box_polytope_.vertices().size(), 0);
  for (int f = 0; f < box_polytope_.face_count(); ++f) {
    if (!back_facing_[f]) continue;
    for (const int v : box_polytope_.face(f)) {
      if (far_mark_[v]) continue;
      far_mark_[v] = 1;
      points_.push_back(box_polytope_.vertices()[v]);
    }
  }
}

}  // namespace cellwatch
