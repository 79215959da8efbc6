#include "engine/voxel_occupancy.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "kernels/row_interval.h"
#include "sensors/config_error.h"
#include "sensors/number_text.h"

namespace cellwatch {

namespace {

// Slack for marking: hull vertices and clipped fused objects may lie this far outside a plane.
constexpr double kSlack = 1e-7;
// Planes per hull the mark scratch holds from the start (shadow hulls: tens, rarely hundreds).
constexpr std::size_t kPlaneReserve = 512;

// Sets bits i0..i1 (inclusive) of a row.
void set_run(std::uint64_t* row, int i0, int i1) {
  for (int w = i0 >> 6; w <= i1 >> 6; ++w) {
    const int a = std::max(i0, w << 6) & 63, b = std::min(i1, (w << 6) + 63) & 63;
    const std::uint64_t upper = b == 63 ? ~0ull : (2ull << b) - 1;
    row[w] |= upper & ~((1ull << a) - 1);
  }
}

bool any_in_run(const std::uint64_t* row, int i0, int i1) {
  for (int w = i0 >> 6; w <= i1 >> 6; ++w) {
    const int a = std::max(i0, w << 6) & 63, b = std::min(i1, (w << 6) + 63) & 63;
    const std::uint64_t upper = b == 63 ? ~0ull : (2ull << b) - 1;
    if (row[w] & upper & ~((1ull << a) - 1)) return true;
  }
  return false;
}

}  // namespace

VoxelOccupancy::VoxelOccupancy(const Config& config) : config_(config) {
  if (!(config_.voxel > 0) || !std::isfinite(config_.voxel))
    throw ConfigError("voxels: the voxel size must be > 0, got " + number_text(config_.voxel));
}

void VoxelOccupancy::reset(const Aabb& bounds, int sensors) {
  const double v = config_.voxel;
  origin_ = bounds.min;
  const Vec3 size = bounds.size();
  nx_ = std::max(1, static_cast<int>(std::ceil(size.x / v)));
  ny_ = std::max(1, static_cast<int>(std::ceil(size.y / v)));
  nz_ = std::max(1, static_cast<int>(std::ceil(size.z / v)));
  words_ = (nx_ + 63) / 64;
  const std::size_t total = static_cast<std::size_t>(words_) * ny_ * nz_;
  sensor_bits_.resize(sensors);
  scratch_.resize(sensors);
  for (PlaneRows& pr : scratch_)  // hull planes, with room to spare: no allocation per cycle
    for (auto* b : {&pr.c, &pr.ny, &pr.nz, &pr.inv_nx, &pr.t}) b->reserve(kPlaneReserve);
  for (PlaneRows& pr : scratch_)  // one z-range per voxel column
    for (auto* b : {&pr.z_lo, &pr.z_hi}) b->reserve(static_cast<size_t>(ny_));
  for (auto& bits : sensor_bits_) bits.assign(total, 0);
  all_.assign(total, 0);
}

bool VoxelOccupancy::index_range(const Aabb& box, int lo[3], int hi[3]) const {
  if (box.empty()) return false;
  const double v = config_.voxel;
  const double mins[3] = {box.min.x - origin_.x, box.min.y - origin_.y, box.min.z - origin_.z};
  const double maxs[3] = {box.max.x - origin_.x, box.max.y - origin_.y, box.max.z - origin_.z};
  const int n[3] = {nx_, ny_, nz_};
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor((mins[a] - kSlack) / v), h = std::floor((maxs[a] + kSlack) / v);
    if (!(h >= 0) || !(l < n[a])) return false;
    lo[a] = static_cast<int>(std::max(0.0, l));
    hi[a] = static_cast<int>(std::min<double>(n[a] - 1, h));
  }
  return true;
}

void VoxelOccupancy::clear(int sensor) {
  std::fill(sensor_bits_[sensor].begin(), sensor_bits_[sensor].end(), 0);
}

void VoxelOccupancy::mark(int sensor, std::span<const ShadowHull> hulls) {
  std::uint64_t* bits = sensor_bits_[sensor].data();
  PlaneRows& pr = scratch_[sensor];
  const double v = config_.voxel, e = v / 2;
  for (const ShadowHull& h : hulls) {
    int lo[3], hi[3];
    if (!index_range(h.polytope.bounds(), lo, hi)) continue;
    // Per voxel column (j), the rows (k) its y-slab of the hull reaches (slab_rows); per row, the
    // voxel centres x whose voxel is not wholly outside any plane: n.c - e |n|_1 <= d, i.e. with
    // r = d + e |n|_1 - n_y y_c - n_z z_c: x_c <= r / n_x (n_x > 0), x_c >= r / n_x (n_x < 0),
    // r >= 0 (n_x = 0).
    const auto planes = h.polytope.planes();
    const size_t m = planes.size();
    if (m > pr.c.capacity())  // more than ever before: grow with headroom
      for (auto* b : {&pr.c, &pr.ny, &pr.nz, &pr.inv_nx, &pr.t}) b->reserve(2 * m);
    pr.c.resize(m), pr.ny.resize(m), pr.nz.resize(m), pr.inv_nx.resize(m), pr.t.resize(m);
    size_t front = 0, back = m;  // upper bounds from the front, flat planes from the back
    auto put = [&](size_t slot, const Plane& p) {
      const Vec3& n = p.normal;
      pr.c[slot] = p.offset + kSlack + e * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
      pr.ny[slot] = n.y;
      pr.nz[slot] = n.z;
      pr.inv_nx[slot] = std::fabs(n.x) < 1e-12 ? 0.0 : 1.0 / n.x;
    };
    for (const Plane& p : planes)
      if (p.normal.x >= 1e-12) put(front++, p);
    const int upper = static_cast<int>(front);  // [0, upper): n_x > 0
    for (const Plane& p : planes)
      if (p.normal.x <= -1e-12) put(front++, p);
    const int lower = static_cast<int>(front);  // [upper, lower): n_x < 0; the rest: flat
    for (const Plane& p : planes)
      if (std::fabs(p.normal.x) < 1e-12) put(--back, p);
    const int count = static_cast<int>(m);
    slab_rows(h.polytope, lo[1], hi[1], pr.z_lo, pr.z_hi);
    for (int j = lo[1]; j <= hi[1]; ++j) {
      const double yc = origin_.y + (j + 0.5) * v;
      // Only the rows whose voxels can meet the hull's part in this column's y-slab.
      const double z_lo = pr.z_lo[static_cast<size_t>(j - lo[1])], z_hi = pr.z_hi[static_cast<size_t>(j - lo[1])];
      if (!(z_lo <= z_hi)) continue;
      const int k0 = std::max(lo[2], static_cast<int>(std::max(-1.0, std::floor((z_lo - kSlack - origin_.z) / v))));
      const int k1 = std::min(hi[2], static_cast<int>(std::min<double>(nz_, std::floor((z_hi + kSlack - origin_.z) / v))));
      for (int q = 0; q < count; ++q) pr.t[q] = pr.c[q] - pr.ny[q] * yc;
      const RowPlanes rows{pr.t.data(), pr.nz.data(), pr.inv_nx.data(), upper, lower, count};
      for (int k = k0; k <= k1; ++k) {
        const RowInterval x = row_interval(rows, origin_.z + (k + 0.5) * v);
        if (!(x.lo <= x.hi)) continue;
        const double i0 = std::ceil((x.lo - origin_.x) / v - 0.5), i1 = std::floor((x.hi - origin_.x) / v - 0.5);
        const int a = static_cast<int>(std::max<double>(lo[0], i0)), b = static_cast<int>(std::min<double>(hi[0], i1));
        if (a <= b) set_run(bits + row(j, k), a, b);
      }
    }
  }
}

void VoxelOccupancy::slab_rows(const ConvexPolytope& hull, int j0, int j1, std::vector<double>& z_lo,
                               std::vector<double>& z_hi) const {
  // Per voxel column j0..j1, the z-range of hull ∩ {y in the column's y-slab, grown by the slack}:
  // attained at vertices of that intersection, which lie on the hull's edges. Each edge (seen from
  // both of its faces) is clipped to the slabs of the columns it spans: one pass over the edges.
  const double v = config_.voxel;
  const int n = j1 - j0 + 1;
  z_lo.assign(static_cast<size_t>(n), INFINITY);
  z_hi.assign(static_cast<size_t>(n), -INFINITY);
  const auto vertices = hull.vertices();
  for (int f = 0; f < hull.face_count(); ++f) {
    const auto face = hull.face(f);
    for (size_t a = 0; a < face.size(); ++a) {
      const Vec3& p = vertices[face[a]];
      const Vec3& q = vertices[face[(a + 1) % face.size()]];
      const double y_min = std::min(p.y, q.y), y_max = std::max(p.y, q.y);
      const int ja = std::max(j0, static_cast<int>(std::max(-1.0, std::floor((y_min - kSlack - origin_.y) / v))));
      const int jb = std::min(j1, static_cast<int>(std::min<double>(ny_, std::floor((y_max + kSlack - origin_.y) / v))));
      if (ja > jb) continue;
      const double zp_lo = std::min(p.z, q.z), zp_hi = std::max(p.z, q.z);
      const double dy = q.y - p.y;
      // An edge within one slab, or too flat in y for a slope: its whole z-range (a superset of
      // its part in the slab; the part itself for an edge inside the slab).
      if (ja == jb || !(std::fabs(dy) > 1e-5 * v)) {
        for (int j = ja; j <= jb; ++j) {
          double& lo = z_lo[static_cast<size_t>(j - j0)];
          double& hi = z_hi[static_cast<size_t>(j - j0)];
          lo = std::min(lo, zp_lo);
          hi = std::max(hi, zp_hi);
        }
        continue;
      }
      // Otherwise z is linear in y along the edge: its part in a slab spans the z of the slab's
      // bounds clamped to the edge's y-range (one division per edge, none per slab).
      const double slope = (q.z - p.z) / dy;
      for (int j = ja; j <= jb; ++j) {
        const double ya = std::max(y_min, origin_.y + j * v - kSlack);
        const double yb = std::min(y_max, origin_.y + (j + 1) * v + kSlack);
        if (ya > yb) continue;
        const double za = p.z + (ya - p.y) * slope, zb = p.z + (yb - p.y) * slope;
        double& lo = z_lo[static_cast<size_t>(j - j0)];
        double& hi = z_hi[static_cast<size_t>(j - j0)];
        lo = std::min({lo, za, zb});
        hi = std::max({hi, za, zb});
      }
    }
  }
}

void VoxelOccupancy::combine() {
  if (sensor_bits_.empty()) return;
  std::copy(sensor_bits_[0].begin(), sensor_bits_[0].end(), all_.begin());
  for (std::size_t s = 1; s < sensor_bits_.size(); ++s) {
    const std::uint64_t* b = sensor_bits_[s].data();
    std::uint64_t* a = all_.data();
    for (std::size_t w = 0; w < all_.size(); ++w) a[w] &= b[w];  // vectorised by the compiler
  }
}

bool VoxelOccupancy::any_marked(const Aabb& box) const {
  int lo[3], hi[3];
  if (!index_range(box, lo, hi)) return false;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      if (any_in_run(all_.data() + row(j, k), lo[0], hi[0])) return true;
  return false;
}

Aabb VoxelOccupancy::marked_bounds(const Aabb& box) const {
  Aabb out;
  int lo[3], hi[3];
  if (!index_range(box, lo, hi)) return out;
  const double v = config_.voxel;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j) {
      const std::uint64_t* r = all_.data() + row(j, k);
      if (!any_in_run(r, lo[0], hi[0])) continue;
      int first = lo[0], last = hi[0];
      while (!((r[first >> 6] >> (first & 63)) & 1)) ++first;
      while (!((r[last >> 6] >> (last & 63)) & 1)) --last;
      out.extend(origin_ + Vec3{first * v, j * v, k * v});
      out.extend(origin_ + Vec3{(last + 1) * v, (j + 1) * v, (k + 1) * v});
    }
  return out;
}

bool VoxelOccupancy::voxel_of(const Vec3& p, int& i, int& j, int& k) const {
  // Points within the slack of the grid's faces count as in its outer voxels.
  const double v = config_.voxel;
  const double c[3] = {p.x - origin_.x, p.y - origin_.y, p.z - origin_.z};
  const int n[3] = {nx_, ny_, nz_};
  int* out[3] = {&i, &j, &k};
  for (int a = 0; a < 3; ++a) {
    if (!(c[a] >= -kSlack && c[a] <= n[a] * v + kSlack)) return false;
    *out[a] = std::clamp(static_cast<int>(std::floor(c[a] / v)), 0, n[a] - 1);
  }
  return true;
}

bool VoxelOccupancy::marked(const Vec3& p) const {
  int i, j, k;
  return voxel_of(p, i, j, k) && ((all_[row(j, k) + (i >> 6)] >> (i & 63)) & 1);
}

bool VoxelOccupancy::marked(int sensor, const Vec3& p) const {
  int i, j, k;
  return voxel_of(p, i, j, k) && ((sensor_bits_[sensor][row(j, k) + (i >> 6)] >> (i & 63)) & 1);
}

long VoxelOccupancy::marked_count() const {
  long c = 0;
  for (const std::uint64_t w : all_) c += std::popcount(w);
  return c;
}

}  // namespace cellwatch
