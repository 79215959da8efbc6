#include "kernels/quick_hull.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/exact_predicates.h"

namespace cellwatch {

namespace {

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;
// Bounds on a face's unit normal error, in units of kUnitRoundoff: accurate_cross's (about one
// unit in the last place per component, plus the normalisation), and the most a rounded cross
// product may err to be used (its faces get a wider margin in emit(); distances stay within tau_).
constexpr double kAccurateNormalError = 4;
constexpr double kNormalBudget = 96;

}  // namespace

HullStatus QuickHull::build(std::span<const Vec3> points, ConvexPolytope& out, const HullOptions& options) {
  HullStatus status;
  HullFrame frame;
  insertions_ = 0;
  if (decide_without_3d_hull(points, options, degenerate_, out, status, frame)) return status;
  p_ = points;
  if (run() && emit(out)) return HullStatus::ok;
  return nearly_flat_or_failed(points, frame, options, degenerate_, out);
}

int QuickHull::add_face(int a, int b, int c) {
  int f;
  if (!free_faces_.empty()) {
    f = free_faces_.back();
    free_faces_.pop_back();
  } else {
    // Slots past face_count_ are last build's: reused as they are (add_face sets every field).
    f = face_count_++;
    if (f == static_cast<int>(faces_.size())) faces_.emplace_back();
  }
  // Field by field: assigning a value-initialised Face went through a zeroed temporary.
  Face& face = faces_[f];
  face.v[0] = a, face.v[1] = b, face.v[2] = c;
  face.adj[0] = face.adj[1] = face.adj[2] = -1;  // every caller sets all three
  face.outside = face.farthest = face.group = -1;
  face.farthest_distance = 0;
  face.visited = face.hidden = 0;
  // The rounded cross product of the rounded edge vectors first: each component errs by at most
  // 5 eps/2 times the sum of its two products' magnitudes (two rounded differences, two products,
  // one subtraction), so the normal errs by at most 5 eps/2 |P| with P those sums, and the unit
  // normal by twice that over |n| plus the normalisation's round-off. Where that stays below
  // kNormalBudget (all but slivers), it is used; else the accurate cross product.
  const Vec3 &pa = p_[a], &pb = p_[b], &pc = p_[c];
  const double ux = pb.x - pa.x, uy = pb.y - pa.y, uz = pb.z - pa.z;
  const double vx = pc.x - pa.x, vy = pc.y - pa.y, vz = pc.z - pa.z;
  Vec3 n{uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
  const Vec3 p{std::fabs(uy * vz) + std::fabs(uz * vy), std::fabs(uz * vx) + std::fabs(ux * vz),
               std::fabs(ux * vy) + std::fabs(uy * vx)};
  double area2 = norm(n);
  double error = 10 * norm(p) / area2 + 4;  // in units of eps / 2; NaN or inf for area2 = 0
  if (!(error <= kNormalBudget)) {
    n = accurate_cross(pa, pb, pc);
    area2 = norm(n);
    error = kAccurateNormalError;
  }
  face.area2 = area2;
  face.normal = area2 > 0 ? n / area2 : Vec3{};
  face.normal_error = error;
  face.offset = dot(face.normal, pa);
  face.alive = true;
  return f;
}

// Signed distance of point p above the face's plane, rounded; its error is below tau_.
double QuickHull::distance(const Face& f, int p) const { return dot(f.normal, p_[p]) - f.offset; }

bool QuickHull::above(const Face& f, int p) const {
  const double d = distance(f, p);
  if (d > tau_) return true;
  if (d < -tau_) return false;
  return orientation(p_[f.v[0]], p_[f.v[1]], p_[f.v[2]], p_[p]) > 0;
}

// Puts p on the outside list of the first candidate it lies clearly above (any face it is above
// will do; testing every candidate to find the farthest costs more than it saves), else of the
// one it lies farthest above; drops it when it lies above none (then it is inside the hull, by
// quickhull's partition lemma).
void QuickHull::assign(int p, std::span<const int> candidates) {
  int best = -1;
  double best_distance = -std::numeric_limits<double>::infinity();
  for (const int f : candidates) {
    const double d = distance(faces_[f], p);
    if (d > best_distance && above(faces_[f], p)) best = f, best_distance = d;
    if (best_distance > tau_) break;
  }
  if (best < 0) return;
  Face& face = faces_[best];
  next_[p] = face.outside;
  face.outside = p;
  if (face.farthest < 0 || best_distance > face.farthest_distance) face.farthest = p, face.farthest_distance = best_distance;
}

bool QuickHull::run() {
  const int n = static_cast<int>(p_.size());
  scale_ = 0;
  for (const Vec3& q : p_) scale_ = std::max(scale_, std::fabs(q.x) + std::fabs(q.y) + std::fabs(q.z));
  // A rounded distance errs by at most (3 + kNormalBudget) eps * scale (198 eps / 2 * scale);
  // keep a margin above that.
  tau_ = 256 * kUnitRoundoff * scale_;
  face_count_ = 0;
  free_faces_.clear();
  work_.clear();
  next_.assign(n, -1);
  point_stamp_.assign(n, 0);
  point_slot_.assign(n, -1);
  stamp_ = 0;

  // Initial simplex: the farthest pair of axis extremes, the point farthest from their line and
  // the one farthest from their plane.
  int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      if (p_[i][a] < p_[lo[a]][a]) lo[a] = i;
      if (p_[i][a] > p_[hi[a]][a]) hi[a] = i;
    }
  int i0 = lo[0], i1 = hi[0];
  for (int a = 1; a < 3; ++a)
    if (squared_norm(p_[hi[a]] - p_[lo[a]]) > squared_norm(p_[i1] - p_[i0])) i0 = lo[a], i1 = hi[a];
  int i2 = -1, i3 = -1;
  double best = 0;
  for (int i = 0; i < n; ++i) {
    const double d = squared_norm(cross(p_[i] - p_[i0], p_[i1] - p_[i0]));
    if (d > best) best = d, i2 = i;
  }
  if (i2 < 0) return false;
  const Vec3 base = accurate_cross(p_[i0], p_[i1], p_[i2]);
  best = 0;
  for (int i = 0; i < n; ++i) {
    const double d = std::fabs(dot(base, p_[i] - p_[i0]));
    if (d > best) best = d, i3 = i;
  }
  if (i3 < 0) return false;
  const int side = orientation(p_[i0], p_[i1], p_[i2], p_[i3]);
  if (side == 0) return false;
  if (side > 0) std::swap(i1, i2);  // the fourth point must lie below the base face
  const int simplex[4] = {add_face(i0, i1, i2), add_face(i1, i0, i3), add_face(i2, i1, i3), add_face(i0, i2, i3)};
  for (const int f : simplex) {
    for (int k = 0; k < 3; ++k) {
      const int a = faces_[f].v[k], b = faces_[f].v[(k + 1) % 3];
      for (const int g : simplex)
        for (int m = 0; m < 3; ++m)
          if (g != f && faces_[g].v[m] == b && faces_[g].v[(m + 1) % 3] == a) faces_[f].adj[k] = g;
    }
  }
  for (int i = 0; i < n; ++i)
    if (i != i0 && i != i1 && i != i2 && i != i3) assign(i, simplex);
  for (const int f : simplex)
    if (faces_[f].outside >= 0) work_.push_back(f);
  insertions_ = 4;

  while (!work_.empty()) {
    const int f = work_.back();
    work_.pop_back();
    if (!faces_[f].alive || faces_[f].outside < 0) continue;
    if (++insertions_ > n) return false;  // every step adds a point as a vertex
    const int eye = faces_[f].farthest;
    if (!find_horizon(f, eye)) return false;
    // The cone from the eye over the horizon, counter-clockwise like the faces it replaces.
    new_faces_.clear();
    for (const Edge& e : ordered_) {
      const int a = faces_[e.face].v[e.k], b = faces_[e.face].v[(e.k + 1) % 3], g = faces_[e.face].adj[e.k];
      const int nf = add_face(a, b, eye);
      faces_[nf].adj[0] = g;
      for (int m = 0; m < 3; ++m)
        if (faces_[g].v[m] == b && faces_[g].v[(m + 1) % 3] == a) faces_[g].adj[m] = nf;
      new_faces_.push_back(nf);
    }
    const int h = static_cast<int>(new_faces_.size());
    for (int j = 0; j < h; ++j) {
      faces_[new_faces_[j]].adj[1] = new_faces_[(j + 1) % h];
      faces_[new_faces_[j]].adj[2] = new_faces_[(j + h - 1) % h];
    }
    for (const int vf : visible_) {
      for (int q = faces_[vf].outside; q >= 0;) {
        const int after = next_[q];
        if (q != eye) assign(q, new_faces_);
        q = after;
      }
      faces_[vf].alive = false;
      faces_[vf].outside = -1;
      free_faces_.push_back(vf);
    }
    for (const int nf : new_faces_)
      if (faces_[nf].outside >= 0) work_.push_back(nf);
  }
  return true;
}

// Marks the faces the eye lies above (a connected region around `start`) and puts the boundary
// edges of that region into `ordered_` as one closed loop. False if they do not form one loop
// (which exact predicates rule out; the check keeps a bug from becoming a broken polytope).
bool QuickHull::find_horizon(int start, int eye) {
  ++stamp_;
  visible_.clear();
  horizon_.clear();
  stack_.clear();
  faces_[start].visited = stamp_;
  visible_.push_back(start);
  stack_.push_back({start, 0, 0});
  while (!stack_.empty()) {
    Step& top = stack_.back();
    if (top.k == 3) {
      stack_.pop_back();
      continue;
    }
    const int face = top.face, k = (top.first + top.k) % 3;
    ++top.k;
    const int g = faces_[face].adj[k];
    if (faces_[g].visited == stamp_) continue;
    if (faces_[g].hidden != stamp_) {
      if (above(faces_[g], eye)) {
        faces_[g].visited = stamp_;
        visible_.push_back(g);
        int back = 0;
        while (back < 3 && faces_[g].adj[back] != face) ++back;
        stack_.push_back({g, (back + 1) % 3, 0});
        continue;
      }
      faces_[g].hidden = stamp_;
    }
    horizon_.push_back({face, k});
  }
  // Chain the edges by their start vertices: one loop through distinct vertices.
  const int h = static_cast<int>(horizon_.size());
  if (h < 3) return false;
  for (int j = 0; j < h; ++j) {
    const int a = faces_[horizon_[j].face].v[horizon_[j].k];
    if (point_stamp_[a] == stamp_) return false;
    point_stamp_[a] = stamp_;
    point_slot_[a] = j;
  }
  ordered_.clear();
  int j = 0;
  for (int step = 0; step < h; ++step) {
    ordered_.push_back(horizon_[j]);
    const Edge& e = horizon_[j];
    const int b = faces_[e.face].v[(e.k + 1) % 3];
    if (point_stamp_[b] != stamp_) return false;
    j = point_slot_[b];
  }
  return j == 0;
}

// Groups the alive faces into coplanar patches: flood fill from the largest faces, taking a
// neighbour when it faces the same way and its vertices lie within tau_ of the seed's plane.
void QuickHull::group_coplanar_faces() {
  // Sorted with their areas beside them (no lookups into faces_ per comparison); the comparisons
  // see the same areas, so ties end in the same order as sorting the indices by area would.
  std::sort(alive_.begin(), alive_.end(), [](const AliveFace& a, const AliveFace& b) { return a.area2 > b.area2; });
  group_faces_.clear();
  group_begin_.clear();
  for (const AliveFace& alive : alive_) {
    const int seed = alive.face;
    if (faces_[seed].group >= 0) continue;
    const int group = static_cast<int>(group_begin_.size());
    const int begin = static_cast<int>(group_faces_.size());
    group_begin_.push_back(begin);
    faces_[seed].group = group;
    group_faces_.push_back(seed);
    const Vec3 n = faces_[seed].normal;
    const double d = faces_[seed].offset;
    for (size_t q = static_cast<size_t>(begin); q < group_faces_.size(); ++q) {
      const int f = group_faces_[q];
      for (int k = 0; k < 3; ++k) {
        const int g = faces_[f].adj[k];
        const Face& other = faces_[g];
        if (other.group >= 0 || !(dot(n, other.normal) > 0)) continue;
        // Only the vertex across the shared edge needs the test: the edge's two are f's, which
        // passed it (the seed's own lie within a few eps * scale of its plane, far below tau_).
        const int a = faces_[f].v[k], b = faces_[f].v[(k + 1) % 3];
        int apex = other.v[0];
        for (const int v : other.v) apex = v != a && v != b ? v : apex;
        if (!(std::fabs(dot(n, p_[apex]) - d) <= tau_)) continue;
        faces_[g].group = group;
        group_faces_.push_back(g);
      }
    }
  }
  group_begin_.push_back(static_cast<int>(group_faces_.size()));
}

// Appends the polygon of a group of faces: its boundary loop, or every triangle on its own when
// the boundary is not one simple loop (a patch with a hole or a pinched vertex).
void QuickHull::add_group_polygon(int group, int begin, int end) {
  auto add_triangle = [&](int f) {
    for (const int v : faces_[f].v) poly_index_.push_back(v);
    poly_begin_.push_back(static_cast<int>(poly_index_.size()));
    poly_face_.push_back(f);
  };
  if (end - begin == 1) {
    add_triangle(group_faces_[begin]);
    return;
  }
  ++loop_stamp_;
  int count = 0, first = -1;
  bool simple = true;
  for (int q = begin; q < end && simple; ++q) {
    const Face& f = faces_[group_faces_[q]];
    for (int k = 0; k < 3; ++k) {
      if (faces_[f.adj[k]].group == group) continue;
      const int a = f.v[k];
      if (point_stamp_[a] == loop_stamp_) simple = false;  // two boundary edges leave a
      point_stamp_[a] = loop_stamp_;
      point_slot_[a] = f.v[(k + 1) % 3];
      first = a;
      ++count;
    }
  }
  const size_t mark = poly_index_.size();
  if (simple) {
    int v = first, m = 0;
    do {
      poly_index_.push_back(v);
      v = point_slot_[v];
      ++m;
    } while (v != first && m <= count && point_stamp_[v] == loop_stamp_);
    simple = v == first && m == count;
  }
  if (simple) {
    poly_begin_.push_back(static_cast<int>(poly_index_.size()));
    poly_face_.push_back(group_faces_[begin]);  // the seed: the group's largest face
    return;
  }
  poly_index_.resize(mark);
  for (int q = begin; q < end; ++q) add_triangle(group_faces_[q]);
}

bool QuickHull::emit(ConvexPolytope& out) {
  const int n = static_cast<int>(p_.size());
  alive_.clear();
  hull_points_.clear();
  out_index_.assign(n, -1);  // first: marks hull vertices
  for (int f = 0; f < face_count_; ++f) {
    if (!faces_[f].alive) continue;
    alive_.push_back({faces_[f].area2, f});
    for (const int v : faces_[f].v) {
      if (out_index_[v] >= 0) continue;
      out_index_[v] = 0;
      hull_points_.push_back(v);
    }
  }
  group_coplanar_faces();

  // Polygons as point indices.
  poly_index_.clear();
  poly_begin_.assign(1, 0);
  poly_face_.clear();
  std::fill(point_stamp_.begin(), point_stamp_.end(), 0);
  loop_stamp_ = 0;
  const int groups = static_cast<int>(group_begin_.size()) - 1;
  for (int g = 0; g < groups; ++g) add_group_polygon(g, group_begin_[g], group_begin_[g + 1]);
  const int polys = static_cast<int>(poly_begin_.size()) - 1;

  // A vertex left between only two polygons lies on their common edge: not a vertex of the hull.
  valence_.assign(n, 0);
  first_poly_.assign(n, -1);
  second_poly_.assign(n, -1);
  removed_.assign(n, 0);
  poly_size_.resize(polys);
  for (int f = 0; f < polys; ++f) {
    poly_size_[f] = poly_begin_[f + 1] - poly_begin_[f];
    for (int i = poly_begin_[f]; i < poly_begin_[f + 1]; ++i) {
      const int v = poly_index_[i];
      (valence_[v]++ == 0 ? first_poly_[v] : second_poly_[v]) = f;
    }
  }
  for (const int v : hull_points_) {
    if (valence_[v] != 2 || poly_size_[first_poly_[v]] < 4 || poly_size_[second_poly_[v]] < 4) continue;
    removed_[v] = 1;
    --poly_size_[first_poly_[v]];
    --poly_size_[second_poly_[v]];
  }

  // Output: each polygon takes the plane of one of its triangles (a merged patch: its seed, the
  // largest). Every hull vertex lies below that triangle's exact plane (the mesh is exactly
  // convex) and its unit normal is accurate to a few eps, so for every input point p (inside the
  // exact hull) the rounded dot(n, p) stays below the largest over the face's own vertices plus
  // `margin`: no pass over all points is needed. The margin: the normal's error e (in units of
  // eps / 2) moves dot(n, p - v) by at most e eps / 2 |p - v| <= e eps S, the two rounded dot
  // products add at most 3 eps / 2 S each; 16 covers those and the offset's own rounding. At least
  // 32 eps / 2 S, the margin of accurate normals.
  const double face_tolerance = 8 * tau_;
  out.clear();
  out.reserve(static_cast<int>(hull_points_.size()), polys, static_cast<int>(poly_index_.size()));
  std::fill(out_index_.begin(), out_index_.end(), -1);
  for (int f = 0; f < polys; ++f) {
    new_faces_.clear();  // reused: the polygon's kept point indices
    for (int i = poly_begin_[f]; i < poly_begin_[f + 1]; ++i)
      if (!removed_[poly_index_[i]]) new_faces_.push_back(poly_index_[i]);
    const Face& seed = faces_[poly_face_[f]];
    const Vec3 normal = seed.normal;
    const double margin = std::max(32.0, 16 + 2 * seed.normal_error) * kUnitRoundoff * scale_;
    double offset = -std::numeric_limits<double>::infinity();
    for (const int v : new_faces_) offset = std::max(offset, dot(normal, p_[v]));
    offset += margin;
    for (int& v : new_faces_) {
      if (offset - dot(normal, p_[v]) > face_tolerance) return false;
      if (out_index_[v] < 0) out_index_[v] = out.add_vertex(p_[v]);
      v = out_index_[v];
    }
    out.add_face(new_faces_, Plane{normal, offset});
  }
  return true;
}

}  // namespace cellwatch
