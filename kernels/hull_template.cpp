#include "kernels/hull_template.h"

#include "kernels/column_passes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cellwatch {

namespace {

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;

}  // namespace

void HullTemplate::clear() {
  point_count_ = 0;
  source_.clear();
  face_indices_.clear();
  face_begin_.clear();
}

void HullTemplate::reserve(int points) {
  const size_t n = static_cast<size_t>(std::max(points, 0));
  source_.reserve(n);
  face_begin_.reserve(2 * n + 1);
  face_indices_.reserve(6 * n);
}

bool HullTemplate::record(std::span<const Vec3> points, const ConvexPolytope& hull) {
  clear();
  reserve(static_cast<int>(points.size()));
  for (const Vec3& v : hull.vertices()) {
    const auto it = std::find_if(points.begin(), points.end(),
                                 [&](const Vec3& p) { return p.x == v.x && p.y == v.y && p.z == v.z; });
    if (it == points.end()) {
      clear();
      return false;
    }
    source_.push_back(static_cast<int>(it - points.begin()));
  }
  face_begin_.push_back(0);
  for (int f = 0; f < hull.face_count(); ++f) {
    const auto face = hull.face(f);
    face_indices_.insert(face_indices_.end(), face.begin(), face.end());
    face_begin_.push_back(static_cast<int>(face_indices_.size()));
  }
  point_count_ = static_cast<int>(points.size());
  return !source_.empty();
}

bool HullTemplate::refit(std::span<const Vec3> points, ConvexPolytope& out, Columns& columns) const {
  if (source_.empty() || static_cast<int>(points.size()) != point_count_) return false;
  double scale = 0;
  std::vector<double>&xs = columns.x, &ys = columns.y, &zs = columns.z;
  xs.clear();
  ys.clear();
  zs.clear();
  for (const Vec3& q : points) {
    scale = std::max(scale, std::fabs(q.x) + std::fabs(q.y) + std::fabs(q.z));
    xs.push_back(q.x);
    ys.push_back(q.y);
    zs.push_back(q.z);
  }
  if (!std::isfinite(scale)) return false;
  // QuickHull's margin and face tolerance (kernels/quick_hull.cpp), so a refit meets its contract.
  const double margin = 32 * kUnitRoundoff * scale;
  const double face_tolerance = 2048 * kUnitRoundoff * scale;
  const double min_area2 = 1e-12 * scale * scale;  // below this a face's normal is not trusted
  const int faces = static_cast<int>(face_begin_.size()) - 1;
  out.clear();
  out.reserve(static_cast<int>(source_.size()), faces, static_cast<int>(face_indices_.size()));
  for (const int s : source_) out.add_vertex(points[s]);
  const std::span<const Vec3> v = out.vertices();
  for (int f = 0; f < faces; ++f) {
    const std::span<const int> face(face_indices_.data() + face_begin_[f], face_begin_[f + 1] - face_begin_[f]);
    Vec3 n;  // Newell's normal: twice the area vector of the polygon
    for (size_t k = 0; k < face.size(); ++k) {
      const Vec3& a = v[face[k]];
      const Vec3& b = v[face[(k + 1) % face.size()]];
      n += Vec3{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
    }
    const double area2 = norm(n);
    if (!(area2 > min_area2)) return false;
    n /= area2;
    const double offset = largest_dot(n, xs.data(), ys.data(), zs.data(), xs.size()) + margin;
    for (const int i : face)
      if (offset - dot(n, v[i]) > face_tolerance) return false;
    out.add_face(face, Plane{n, offset});
  }
  return true;
}

}  // namespace cellwatch
