#include "kernels/convex_hull.h"

#include <algorithm>
#include <cmath>
#include <dlfcn.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "kernels/degenerate_hull.h"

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
  DegenerateHullScratch degenerate;
};

HullScratch& scratch() {
  thread_local HullScratch s;
  return s;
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
  HullStatus status;
  HullFrame frame;
  if (decide_without_3d_hull(points, options, scratch().degenerate, out, status, frame)) return status;
  status = run_qhull(points, out);
  if (status == HullStatus::failed) return nearly_flat_or_failed(points, frame, options, scratch().degenerate, out);
  return status;
}

}  // namespace cellwatch
