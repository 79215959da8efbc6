// qhull as a test oracle, through its reentrant C interface (not libqhullcpp: it replaces
// qh_fprintf for the whole process, which breaks every qhull_r caller in the same binary).
#pragma once

#include <vector>

namespace cellwatch::testing::qhull {

struct Hull {
  std::vector<double> planes;  // 4 per facet: outward unit normal, offset d (n.x <= d inside)
  double volume = 0;           // NaN if qhull failed
  int vertex_count = 0;
};
// `xyz` holds 3 coordinates per point.
Hull hull(const std::vector<double>& xyz);

// Vertices (3 per vertex) of the intersection of the halfspaces n.x <= d (4 numbers each) around
// an interior point, by qhull's 'H'; empty if qhull failed or the intersection is unbounded.
std::vector<double> halfspace_vertices(const std::vector<double>& planes, const double interior[3]);

}  // namespace cellwatch::testing::qhull
