#include "kernels/convex_hull.h"

#include <algorithm>
#include <cmath>
#include <dlfcn.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace cellwatch {

const char* to_string(HullStatus status) {
  switch (status) {
    case HullStatus::ok: return "ok";
    case HullStatus::thickened: return "thickened";
    case HullStatus::empty_input: return "empty_input";
    case HullStatus::invalid_input: return "invalid_input";
    case HullStatus::failed: return "failed";
  }
  return "unknown";
}

namespace {

// Inputs thinner than this fraction of their length may defeat qhull's precision checks; they get
// the (tight, conservative) prism instead of a failure.
constexpr double kNearlyFlat = 1e-3;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "qhull reads Vec3 arrays as packed doubles");

// Per-thread state reused across calls: qhull's context, its message sink and index scratch.
struct HullScratch {
  HullScratch() { err = fmemopen(err_buffer, sizeof err_buffer, "w"); }
  ~HullScratch() {
    if (err) std::fclose(err);
  }
  HullScratch(const HullScratch&) = delete;
  HullScratch& operator=(const HullScratch&) = delete;

  qhT qh;
  // qhull's messages (errors, precision warnings) land here instead of stderr; they are not
  // reported, the status is. fmemopen needs no file system.
  char err_buffer[4096] = {};
  FILE* err = nullptr;
  std::vector<int> vertex_index;  // qhull vertex id -> output vertex
  std::vector<int> face;          // one face's output vertex indices
  std::vector<Vec3> plane_points;  // degenerate inputs: 2-d hull in the frame's (e0, e1) plane
  std::vector<Vec3> chain;         // monotone-chain work space
};

HullScratch& scratch() {
  thread_local HullScratch s;
  return s;
}

// An orthonormal right-handed frame fitted to the points: e0 along their longest extent from
// points[0], e1 across it, e2 = e0 x e1. `rank` is the number of axes along which the points
// spread by at least the thickness (0: coincident, 1: collinear, 2: coplanar, 3: solid).
struct Frame {
  Vec3 origin, e[3];
  int rank = 0;
  double length = 0;     // distance from origin to the farthest point
  double thickness = 0;  // extent along e2 (rank >= 2)
};

Vec3 any_perpendicular(const Vec3& d) {
  const Vec3 a = std::fabs(d.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return normalized(cross(d, a));
}

Frame fit_frame(std::span<const Vec3> points, double thickness) {
  Frame f;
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

double cross2(const Vec3& o, const Vec3& a, const Vec3& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain on (x, y) (z ignored): `pts` becomes its hull, counter-clockwise,
// collinear points dropped.
void hull_2d(std::vector<Vec3>& pts, std::vector<Vec3>& chain) {
  std::sort(pts.begin(), pts.end(), [](const Vec3& a, const Vec3& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  const size_t n = pts.size();
  if (n < 3) return;
  chain.resize(2 * n);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross2(chain[k - 2], chain[k - 1], pts[i]) <= 0) --k;
    chain[k++] = pts[i];
  }
  for (size_t i = n - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross2(chain[k - 2], chain[k - 1], pts[i]) <= 0) --k;
    chain[k++] = pts[i];
  }
  pts.assign(chain.begin(), chain.begin() + static_cast<std::ptrdiff_t>(k - 1));
}

// Degenerate input: the prism over the points' 2-d hull in the frame's (e0, e1) plane (a rectangle
// of their extents for rank < 2), spanning their extent along e2; every axis the points do not
// span is grown by `thickness` on both sides. Offsets get a round-off margin for the frame change
// so that every input point satisfies every plane.
void thickened_hull(std::span<const Vec3> points, const Frame& f, double thickness, ConvexPolytope& out) {
  HullScratch& s = scratch();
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

  std::vector<Vec3>& poly = s.plane_points;
  poly.clear();
  if (f.rank == 2) {
    for (const Vec3& p : points) {
      const Vec3 r = p - f.origin;
      poly.push_back({dot(r, f.e[0]), dot(r, f.e[1]), 0});
    }
    hull_2d(poly, s.chain);
  }
  if (poly.size() < 3) {
    poly.assign({{lo[0], lo[1], 0}, {hi[0], lo[1], 0}, {hi[0], hi[1], 0}, {lo[0], hi[1], 0}});
  }

  const int m = static_cast<int>(poly.size());
  out.clear();
  out.reserve(2 * m, m + 2, 6 * m);
  for (int level = 0; level < 2; ++level) {
    const double z = level == 0 ? lo[2] : hi[2];
    for (const Vec3& q : poly) out.add_vertex(f.origin + q.x * f.e[0] + q.y * f.e[1] + z * f.e[2]);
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

// Fills `out` from a finished qhull run. Must run under qhull's error jump (qh_facet3vertex may
// raise a qhull error): only trivially destructible locals live here.
void extract_hull(qhT* qh, HullScratch& s, ConvexPolytope& out) {
  out.clear();
  out.reserve(qh->num_vertices, qh->num_facets, 3 * qh->num_facets + 2 * qh->num_vertices);
  s.vertex_index.assign(qh->vertex_id + 1, -1);
  facetT* facet;
  FORALLfacets {
    setT* vertices = qh_facet3vertex(qh, facet);
    s.face.clear();
    vertexT *vertex, **vertexp;
    FOREACHvertex_(vertices) {
      int& index = s.vertex_index[vertex->id];
      if (index < 0) {
        const double* c = vertex->point;
        index = out.add_vertex({c[0], c[1], c[2]});
      }
      s.face.push_back(index);
    }
    qh_settempfree(qh, &vertices);
    const Vec3 n{facet->normal[0], facet->normal[1], facet->normal[2]};
    // Order counter-clockwise seen from outside: Newell's normal must agree with qhull's.
    Vec3 newell;
    const auto v = out.vertices();
    for (size_t k = 0; k < s.face.size(); ++k) newell += cross(v[s.face[k]], v[s.face[(k + 1) % s.face.size()]]);
    if (dot(newell, n) < 0) std::reverse(s.face.begin(), s.face.end());
    // Outer plane: qhull's bound on how far any input point lies above this facet (its
    // maxoutside, checked over all points by qh_check_maxout, plus the distance round-off).
    realT outer = 0;
    qh_outerinner(qh, facet, &outer, nullptr);
    double offset = -facet->offset + std::max(0.0, outer);
    for (int i : s.face) offset = std::max(offset, dot(n, v[i]));
    out.add_face(s.face, Plane{n, offset});
  }
}

// libqhullcpp replaces qh_fprintf for the whole process with a version that calls exit() when
// it is handed a plain qhull_r context, as ours is. In a binary that loads it, qhull must not run
// (any warning would end the process): the hull fails instead, which callers treat as unsafe.
bool qhull_may_print() {
  static const bool safe = [] {
    Dl_info info{};
    void* symbol = dlsym(RTLD_DEFAULT, "qh_fprintf");
    if (!symbol || dladdr(symbol, &info) == 0 || !info.dli_fname) return true;
    return std::strstr(info.dli_fname, "qhullcpp") == nullptr;
  }();
  return safe;
}

HullStatus run_qhull(std::span<const Vec3> points, ConvexPolytope& out) {
  HullScratch& s = scratch();
  if (!s.err || !qhull_may_print()) {
    out.clear();
    return HullStatus::failed;
  }
  std::rewind(s.err);
  qhT* qh = &s.qh;
  qh_zero(qh, s.err);
  char command[] = "qhull";
  // qhull does not write to the points with these options (no scaling, no joggle).
  auto* coords = const_cast<coordT*>(&points[0].x);
  int code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords, False, command, nullptr, s.err);
  if (code == 0) {
    code = setjmp(qh->errexit);
    if (code == 0) {
      qh->NOerrexit = False;
      extract_hull(qh, s, out);
    }
    qh->NOerrexit = True;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (code != 0) {
    out.clear();
    return HullStatus::failed;
  }
  return HullStatus::ok;
}

}  // namespace

HullStatus convex_hull(std::span<const Vec3> points, ConvexPolytope& out, const HullOptions& options) {
  if (points.empty()) {
    out.clear();
    return HullStatus::empty_input;
  }
  for (const Vec3& p : points) {
    if (!(std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate && std::fabs(p.z) <= kMaxCoordinate)) {
      out.clear();
      return HullStatus::invalid_input;  // NaN, infinite, or so large that products overflow
    }
  }
  const double thickness = std::max(options.thickness, 0.0);
  const Frame frame = fit_frame(points, thickness);
  if (frame.rank < 3 || points.size() < 4) {
    thickened_hull(points, frame, thickness, out);
    return HullStatus::thickened;
  }
  const HullStatus status = run_qhull(points, out);
  if (status == HullStatus::failed && frame.thickness <= kNearlyFlat * frame.length) {
    Frame flat = frame;
    flat.rank = 2;
    thickened_hull(points, flat, thickness, out);
    return HullStatus::thickened;
  }
  return status;
}

}  // namespace cellwatch
