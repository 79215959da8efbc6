// libccd stays inside this translation unit.
#include "kernels/distance.h"

#include <ccd/ccd.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "kernels/support_point.h"

namespace cellwatch {

const char* to_string(DistanceStatus status) {
  switch (status) {
    case DistanceStatus::separated: return "separated";
    case DistanceStatus::overlapping: return "overlapping";
    case DistanceStatus::failed: return "failed";
  }
  return "unknown";
}

const char* to_string(OverlapStatus status) {
  switch (status) {
    case OverlapStatus::disjoint: return "disjoint";
    case OverlapStatus::overlapping: return "overlapping";
    case OverlapStatus::failed: return "failed";
  }
  return "unknown";
}

namespace {

constexpr unsigned kMaxIterations = 200;
constexpr double kMprTolerance = 1e-10;
// GJK's closest points nearer than this whose distance the certificate cannot confirm to within
// kDistanceTolerance count as contact (see classify).
constexpr double kContactBand = 1e-7;

// A polytope as libccd sees it: its vertices, and their mean (an interior point, for MPR).
struct Shape {
  explicit Shape(const ConvexPolytope& p) : v(p.vertices().data()), n(static_cast<int>(p.vertices().size())) {
    for (int i = 0; i < n; ++i) centre += v[i];
    centre /= n;
  }
  const Vec3* v;
  int n;
  Vec3 centre;
};

Vec3 to_vec(const ccd_vec3_t* c) { return {c->v[0], c->v[1], c->v[2]}; }
void to_ccd(const Vec3& p, ccd_vec3_t* c) { ccdVec3Set(c, p.x, p.y, p.z); }

// The first vertex farthest along d, and how far (kernels/support_point.h, SIMD).
SupportPoint support(const Shape& s, const Vec3& d) {
  return support_point(std::span<const Vec3>(s.v, static_cast<size_t>(s.n)), d);
}
int support_index(const Shape& s, const Vec3& d) { return static_cast<int>(support(s, d).index); }

void support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Shape& s = *static_cast<const Shape*>(obj);
  to_ccd(s.v[support_index(s, to_vec(dir))], out);
}

void centre(const void* obj, ccd_vec3_t* out) { to_ccd(static_cast<const Shape*>(obj)->centre, out); }

// libccd for MPR penetration only (the overlap decision is the own GJK's).
ccd_t make_ccd() {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = support;
  ccd.support2 = support;
  ccd.center1 = centre;
  ccd.center2 = centre;
  ccd.max_iterations = kMaxIterations;
  ccd.mpr_tolerance = kMprTolerance;
  return ccd;
}

// Exact lower bound on the distance from a separating axis u (unit, pointing from a to b): the gap
// between a's support plane and b's. Negative when u does not separate them.
// From the two support points along u (min over b of v.u is exactly -(max of v.(-u)): negation
// and round-to-nearest commute), so GJK's step gets the bound with its support points.
double gap(const SupportPoint& a_along_u, const SupportPoint& b_against_u) {
  return -b_against_u.extent - a_along_u.extent;
}
double gap_along(const Shape& a, const Shape& b, const Vec3& u) { return gap(support(a, u), support(b, -u)); }

// A sharper lower bound from a nearly optimal axis u. Where the closest features are parallel
// (face-face, parallel edges) the witness points are not unique and u may be tilted by their
// round-off, which costs the tilt times the features' extent. The exact axis is orthogonal to both
// closest features; these are the vertices within `slack` of a's maximum and b's minimum along u.
// So u is projected onto the complement of their span, as is the line between the features.
double polished_gap(const Shape& a, const Shape& b, const Vec3& u, double slack) {
  const double a_max = support(a, u).extent, b_min = -support(b, -u).extent;
  Vec3 basis[2];
  int dim = 0;
  bool spans_all = false;
  auto add_feature = [&](const Shape& s, bool is_a, Vec3& anchor) {
    bool have_anchor = false;
    for (int i = 0; i < s.n && !spans_all; ++i) {
      const double h = dot(s.v[i], u);
      if (is_a ? h < a_max - slack : h > b_min + slack) continue;
      if (!have_anchor) {
        anchor = s.v[i];
        have_anchor = true;
        continue;
      }
      Vec3 d = s.v[i] - anchor;
      const double length = norm(d);
      for (int k = 0; k < dim; ++k) d -= dot(d, basis[k]) * basis[k];
      if (norm(d) <= 1e-9 * length) continue;  // already in the span
      if (dim == 2) spans_all = true;
      else basis[dim++] = normalized(d);
    }
  };
  Vec3 anchor_a, anchor_b;
  add_feature(a, true, anchor_a);
  add_feature(b, false, anchor_b);
  if (spans_all) return -Aabb::kInf;
  double best = -Aabb::kInf;
  for (Vec3 axis : {u, anchor_b - anchor_a}) {
    for (int k = 0; k < dim; ++k) axis -= dot(axis, basis[k]) * basis[k];
    const double length = norm(axis);
    if (length > 0 && std::isfinite(length)) best = std::max(best, gap_along(a, b, axis / length));
  }
  return best;
}

bool usable(const ConvexPolytope& p) {
  if (p.empty()) return false;
  for (const Vec3& v : p.vertices()) {
    if (!(std::fabs(v.x) <= kMaxCoordinate && std::fabs(v.y) <= kMaxCoordinate && std::fabs(v.z) <= kMaxCoordinate)) return false;
  }
  return true;
}

// --- cellwatch's own GJK ---
// Gilbert's termination test (the gap between |v| and the support plane along v, certified by
// gap_along) and the closest point of each simplex found by trying every sub-simplex, which is
// robust for these sizes. (FCL's GJK distance ends when a new support point is as far from the
// origin as the current closest point, which symmetric configurations such as aligned boxes
// satisfy long before convergence.)

struct SimplexVertex {
  Vec3 w, a, b;  // w = a - b, a vertex of the Minkowski difference and the vertices it comes from
};

// Barycentric coordinates of the point of aff(s[idx[0..k)]) closest to the origin, if that point
// lies strictly inside their hull (all coordinates positive) and the points are independent.
bool affine_nearest(const SimplexVertex* s, const int* idx, int k, double* lambda) {
  if (k == 1) {
    lambda[0] = 1;
    return true;
  }
  const Vec3& p0 = s[idx[0]].w;
  Vec3 e[3];
  for (int i = 1; i < k; ++i) e[i - 1] = s[idx[i]].w - p0;
  // Normal equations G mu = r for p0 + sum mu_i e_i closest to the origin.
  const int m = k - 1;
  double g[3][3], r[3];
  for (int i = 0; i < m; ++i) {
    r[i] = -dot(e[i], p0);
    for (int j = 0; j < m; ++j) g[i][j] = dot(e[i], e[j]);
  }
  double mu[3];
  if (m == 1) {
    if (!(g[0][0] > 0)) return false;
    mu[0] = r[0] / g[0][0];
  } else {
    const Mat3 G = m == 2 ? Mat3::from_columns({g[0][0], g[1][0], 0}, {g[0][1], g[1][1], 0}, {0, 0, 1})
                          : Mat3::from_columns({g[0][0], g[1][0], g[2][0]}, {g[0][1], g[1][1], g[2][1]},
                                               {g[0][2], g[1][2], g[2][2]});
    const double det = G.determinant();
    double scale = 1;
    for (int i = 0; i < m; ++i) scale *= g[i][i];
    if (!(std::fabs(det) > 1e-12 * scale)) return false;  // (nearly) dependent points
    // Cramer's rule.
    const Vec3 rhs{r[0], r[1], m == 3 ? r[2] : 0};
    for (int c = 0; c < m; ++c) {
      Mat3 Gc = G;
      for (int row = 0; row < 3; ++row) Gc.m[row][c] = rhs[row];
      mu[c] = Gc.determinant() / det;
    }
  }
  double sum = 0;
  for (int i = 0; i < m; ++i) {
    lambda[i + 1] = mu[i];
    sum += mu[i];
  }
  lambda[0] = 1 - sum;
  for (int i = 0; i < k; ++i) {
    if (!(lambda[i] > 0)) return false;
  }
  return true;
}

// Replaces the simplex by the smallest sub-simplex whose hull holds its point nearest to the
// origin; that point and its witnesses are returned. False if no sub-simplex qualifies.
bool reduce_simplex(SimplexVertex* s, int& n, Vec3& v, Vec3& pa, Vec3& pb) {
  double best = Aabb::kInf, best_lambda[4] = {};
  int best_idx[4] = {}, best_k = 0;
  for (int mask = 1; mask < (1 << n); ++mask) {
    int idx[4] = {}, k = 0;
    for (int i = 0; i < n; ++i) {
      if (mask >> i & 1) idx[k++] = i;
    }
    double lambda[4];
    if (!affine_nearest(s, idx, k, lambda)) continue;
    Vec3 p;
    for (int i = 0; i < k; ++i) p += lambda[i] * s[idx[i]].w;
    if (squared_norm(p) < best) {
      best = squared_norm(p);
      best_k = k;
      for (int i = 0; i < k; ++i) best_idx[i] = idx[i], best_lambda[i] = lambda[i];
    }
  }
  if (best_k == 0) return false;
  SimplexVertex kept[4];
  v = pa = pb = Vec3{};
  for (int i = 0; i < best_k; ++i) {
    kept[i] = s[best_idx[i]];
    v += best_lambda[i] * kept[i].w;
    pa += best_lambda[i] * kept[i].a;
    pb += best_lambda[i] * kept[i].b;
  }
  n = best_k;
  for (int i = 0; i < n; ++i) s[i] = kept[i];
  return true;
}

// A GJK distance run. `upper` is |point_b - point_a| (both points lie on their polytopes, so this
// bounds the distance from above); `lower` is the best certified gap along a search direction.
struct GjkDistance {
  bool converged = false;
  bool decided = false;  // stopped at a proof of separation, without closest points (see own_gjk)
  double upper = 0, lower = -Aabb::kInf;
  Vec3 point_a, point_b;
};

// The own GJK from the direction `v` (a guess of a - b at the closest points). With `decide_only`
// (overlap() and penetration() need no distance) it stops as soon as the bound exceeds
// kContactBand: the full run's bound would only grow, so classify() decides the same either way.
GjkDistance own_gjk(const Shape& a, const Shape& b, Vec3 v, bool decide_only = false) {
  GjkDistance r;
  if (!(squared_norm(v) > 0)) v = a.centre - b.centre;
  if (!(squared_norm(v) > 0)) v = {1, 0, 0};
  SimplexVertex s[4];
  int n = 0;
  Vec3 pa, pb;
  double lower = -Aabb::kInf;
  for (unsigned iteration = 0; iteration < kMaxIterations; ++iteration) {
    const double len = norm(v);
    if (!(len > 0)) return r;  // the origin is in the simplex: in contact
    const Vec3 u = -v / len;   // from a towards b
    const SupportPoint sa = support(a, u), sb = support(b, -u);
    const SimplexVertex w{Vec3{}, a.v[sa.index], b.v[sb.index]};
    // Gilbert's bound: the gap between the support planes along u (gap_along).
    lower = std::max(lower, gap(sa, sb));
    if (decide_only && lower > kContactBand) {
      r.converged = r.decided = true;
      r.lower = lower;
      r.upper = std::max(len, lower);  // |v|, v a point of the Minkowski difference
      return r;
    }
    if (n > 0 && len - lower <= 0.5 * kDistanceTolerance) break;
    bool repeated = false;
    for (int i = 0; i < n; ++i) repeated |= s[i].a == w.a && s[i].b == w.b;
    if (repeated) break;  // no progress possible: the bounds are what they are
    s[n] = w;
    s[n].w = w.a - w.b;
    ++n;
    if (!reduce_simplex(s, n, v, pa, pb)) break;
    if (n == 4) return r;  // origin inside a tetrahedron: overlapping
  }
  if (n == 0) return r;
  r.converged = true;
  r.point_a = pa;
  r.point_b = pb;
  r.upper = norm(pb - pa);
  r.lower = lower;
  return r;
}

// The distance run: the own GJK from the centres' difference, its bound polished where the
// closest features are parallel (measured: FCL's GJK in front of it, as before, changed nothing
// on the oracle suites and was no faster; without the polish, face contacts at 0.1 um are not
// certified to within kDistanceTolerance).
GjkDistance gjk_distance(const Shape& a, const Shape& b, bool decide_only) {
  GjkDistance r = own_gjk(a, b, a.centre - b.centre, decide_only);
  if (r.converged && !r.decided && r.upper > 0 && r.upper - r.lower > kDistanceTolerance) {
    const Vec3 u = (r.point_b - r.point_a) / r.upper;
    r.lower = std::max(r.lower, polished_gap(a, b, u, 2 * (r.upper - r.lower)));
  }
  return r;
}

// Overlap decision shared by overlap(), distance() and penetration(), so that they always agree:
// one certified GJK run. "disjoint" is certified: a separating axis with a gap above
// kDistanceTolerance was found. (libccd's GJK intersection test ran in front of it until December
// 2026; all it added was a contact band, now kContactBand, for twice the work on separated pairs:
// bench/gjk_bench.cpp, README "Geometry".)
struct Classification {
  OverlapStatus status = OverlapStatus::failed;
  GjkDistance gjk;
};

Classification classify(const Shape& a, const Shape& b, bool decide_only) {
  Classification c;
  c.gjk = gjk_distance(a, b, decide_only);
  const GjkDistance& g = c.gjk;
  if (!g.converged) {
    c.status = OverlapStatus::overlapping;  // the origin is in GJK's simplex: contact or overlap
  } else if (g.lower > kDistanceTolerance && g.upper - g.lower <= kDistanceTolerance) {
    c.status = OverlapStatus::disjoint;  // certified and tight
  } else if (g.upper <= kContactBand) {
    // So close that the round-off of GJK's direction can tilt the certificate by more than the
    // tolerance (face contact at nanometres): contact, conservatively.
    c.status = OverlapStatus::overlapping;
  } else if (g.lower > kDistanceTolerance) {
    c.status = OverlapStatus::disjoint;  // certified; GJK stalled above the bound
  } else if (g.upper - g.lower <= kDistanceTolerance) {
    c.status = OverlapStatus::overlapping;  // touching within the tolerance (certified within 2x it)
  } else {
    c.status = OverlapStatus::failed;  // GJK claims a distance it cannot back with a separating axis
  }
  return c;
}

}  // namespace

DistanceResult distance(const ConvexPolytope& a, const ConvexPolytope& b) {
  DistanceResult r;
  if (!usable(a) || !usable(b)) return r;
  const Shape sa(a), sb(b);
  const Classification c = classify(sa, sb, false);
  if (c.status != OverlapStatus::disjoint) {
    r.status = c.status == OverlapStatus::overlapping ? DistanceStatus::overlapping : DistanceStatus::failed;
    return r;
  }
  r.status = DistanceStatus::separated;
  r.point_a = c.gjk.point_a;
  r.point_b = c.gjk.point_b;
  // GJK's closest points when they are certified to within the tolerance, else the lower bound
  // (also when round-off puts the witnesses' separation below the certified bound).
  const double lower = c.gjk.lower, upper = c.gjk.upper;
  r.distance = upper - lower <= kDistanceTolerance ? std::max(upper, lower) : lower;
  return r;
}

namespace detail {

namespace {
DistanceResult as_result(const GjkDistance& g) {
  DistanceResult r;
  if (!g.converged) return r;
  r.status = DistanceStatus::separated;
  r.distance = g.upper;
  r.point_a = g.point_a;
  r.point_b = g.point_b;
  return r;
}
}  // namespace

DistanceResult own_gjk(const ConvexPolytope& a, const ConvexPolytope& b) {
  if (!usable(a) || !usable(b)) return {};
  const Shape sa(a), sb(b);
  return as_result(cellwatch::own_gjk(sa, sb, sa.centre - sb.centre));
}

}  // namespace detail

OverlapStatus overlap(const ConvexPolytope& a, const ConvexPolytope& b) {
  if (!usable(a) || !usable(b)) return OverlapStatus::failed;
  const Shape sa(a), sb(b);
  return classify(sa, sb, true).status;
}

Penetration penetration(const ConvexPolytope& a, const ConvexPolytope& b) {
  Penetration r;
  if (!usable(a) || !usable(b)) return r;
  const Shape sa(a), sb(b);
  const Classification c = classify(sa, sb, true);
  r.status = c.status;
  if (c.status != OverlapStatus::overlapping) return r;
  const ccd_t ccd = make_ccd();
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  if (ccdMPRPenetration(&sa, &sb, &ccd, &depth, &dir, &pos) == 0) {
    // libccd moves b along dir; a moves the opposite way.
    r.depth = std::max(0.0, static_cast<double>(depth));
    r.direction = -to_vec(&dir);
    r.position = to_vec(&pos);
    const double len = norm(r.direction);
    if (len > 0 && std::isfinite(len)) {
      r.direction /= len;
      return r;
    }
  }
  // In contact without penetration (MPR reports touching or finds no portal): depth 0; a moves
  // away from b along GJK's line between the nearly touching points, else between their centres.
  Vec3 axis = c.gjk.converged ? c.gjk.point_b - c.gjk.point_a : Vec3{};
  if (!(norm(axis) > 0)) axis = sb.centre - sa.centre;
  if (!(norm(axis) > 0)) {
    r.status = OverlapStatus::failed;
    return r;
  }
  axis = normalized(axis);
  r.depth = 0;
  r.direction = -axis;
  r.position = sa.v[support_index(sa, axis)];
  return r;
}

}  // namespace cellwatch
