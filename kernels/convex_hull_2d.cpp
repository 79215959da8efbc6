#include "kernels/convex_hull_2d.h"

#include <algorithm>

namespace cellwatch {

namespace {
double turn(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
}  // namespace

void convex_hull_2d_sorted(std::span<const Point2> p, std::vector<int>& hull) {
  const int n = static_cast<int>(p.size());
  hull.clear();
  if (n < 3) {
    for (int i = 0; i < n; ++i) hull.push_back(i);
    return;
  }
  hull.resize(2 * static_cast<size_t>(n));
  int k = 0;
  for (int i = 0; i < n; ++i) {  // lower chain (for (x, y) order)
    while (k >= 2 && turn(p[hull[k - 2]], p[hull[k - 1]], p[i]) <= 0) --k;
    hull[k++] = i;
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {  // upper chain, back to the first point
    while (k >= lower && turn(p[hull[k - 2]], p[hull[k - 1]], p[i]) <= 0) --k;
    hull[k++] = i;
  }
  hull.resize(static_cast<size_t>(k - 1));  // the first point closes the chain: once is enough
}

void convex_hull_2d(std::vector<Point2>& points, std::vector<int>& hull) {
  std::sort(points.begin(), points.end(), [](const Point2& a, const Point2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  convex_hull_2d_sorted(points, hull);
}

}  // namespace cellwatch
