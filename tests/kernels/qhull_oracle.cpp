#include "tests/kernels/qhull_oracle.h"

#include <cstdio>
#include <cstring>
#include <limits>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace cellwatch::testing::qhull {

namespace {

// Runs qhull with `command` on `n` points of dimension `dim` and hands the result to `use`.
// Returns false if qhull failed.
template <typename F>
bool run(const char* command, int dim, const std::vector<double>& coords, F&& use) {
  static char sink[1 << 14];
  FILE* err = fmemopen(sink, sizeof sink, "w");
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, err);
  std::vector<char> cmd(command, command + std::strlen(command) + 1);
  std::vector<double> copy = coords;  // qhull may rewrite its input ('H' does)
  const int code = qh_new_qhull(qh, dim, static_cast<int>(copy.size()) / dim, copy.data(), False, cmd.data(), nullptr, err);
  if (code == 0) use(qh);
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (err) std::fclose(err);
  return code == 0;
}

}  // namespace

Hull hull(const std::vector<double>& xyz) {
  Hull h;
  const bool ok = run("qhull", 3, xyz, [&](qhT* qh) {
    qh_getarea(qh, qh->facet_list);
    h.volume = qh->totvol;
    h.vertex_count = qh->num_vertices;
    facetT* facet;
    FORALLfacets h.planes.insert(h.planes.end(), {facet->normal[0], facet->normal[1], facet->normal[2], -facet->offset});
  });
  if (!ok) {
    h.planes.clear();
    h.volume = std::numeric_limits<double>::quiet_NaN();
  }
  return h;
}

std::vector<double> halfspace_vertices(const std::vector<double>& planes, const double interior[3]) {
  std::vector<double> hs;  // qhull's form: n.x + c <= 0
  for (size_t i = 0; i + 3 < planes.size(); i += 4) hs.insert(hs.end(), {planes[i], planes[i + 1], planes[i + 2], -planes[i + 3]});
  char command[160];
  std::snprintf(command, sizeof command, "qhull H%.17g,%.17g,%.17g", interior[0], interior[1], interior[2]);
  std::vector<double> out;
  bool bounded = true;
  const bool ok = run(command, 4, hs, [&](qhT* qh) {
    // Each facet of the dual hull is a vertex of the intersection: interior - normal / offset.
    facetT* facet;
    FORALLfacets {
      if (!(facet->offset < 0)) bounded = false;
      for (int k = 0; k < 3; ++k) out.push_back(qh->feasible_point[k] - facet->normal[k] / facet->offset);
    }
  });
  if (!ok || !bounded) out.clear();
  return out;
}

}  // namespace cellwatch::testing::qhull
