// The voxel layer beside the hulls: a coarse conservative occupancy grid over S's bounds, one
// bitset per sensor, then ANDed over the sensors. A voxel is marked for a sensor whenever it meets
// one of the sensor's shadow hulls (real and known) — every point that sensor may see occupied
// or hidden lies in one of them — so no true point of an object inside S lies in a voxel that is
// not marked by every sensor. Fusion uses the AND to drop partial tuples whose bounding box holds
// no such voxel (no completion can be non-empty) and to tighten its covers; the cycle uses it as a
// second opinion on the obstacle set (a fused object's vertex in an unmarked voxel is a defect).
//
// Marking works row by row along x: for a row of voxels at (y, z), each hull plane bounds the
// voxel centres that are not wholly outside it (the plane pushed out by the voxel's half-size in
// its direction), so a row costs one pass over the hull's planes and its run of marked voxels is
// set word by word. A voxel no plane excludes is marked: a superset of the voxels the hull meets.
// The planes are laid out once per hull, split by the sign of their x component (upper bounds,
// lower bounds, planes parallel to x), with the part that depends only on the plane precomputed
// and the y term once per voxel column: a row then costs one multiply-add and a min or max per
// plane, without branches or divisions (kernels/row_interval.h, in SIMD). Per voxel column only the rows are visited that the hull's
// part in the column's y-slab reaches in z (from the hull's edges clipped to the slab).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/shadow_hull.h"
#include "kernels/aabb.h"

namespace cellwatch {

class VoxelOccupancy {
 public:
  struct Config {
    double voxel = 0.05;  // metres, edge length
  };
  explicit VoxelOccupancy(const Config& config);

  // The grid over `bounds` for `sensors` sensors, everything unmarked (buffers are kept when the
  // grid stays the same size).
  void reset(const Aabb& bounds, int sensors);
  // Everything unmarked for `sensor` (its next cycle: marks add up otherwise).
  void clear(int sensor);
  // Marks every voxel that meets one of `hulls` for `sensor` (one thread per sensor is fine).
  void mark(int sensor, std::span<const ShadowHull> hulls);
  // The AND over the sensors (after every mark).
  void combine();

  // Whether some voxel marked by every sensor meets `box`.
  bool any_marked(const Aabb& box) const;
  // The bounds of the voxels marked by every sensor that meet `box` (empty: none).
  Aabb marked_bounds(const Aabb& box) const;
  // Whether the voxel holding p is marked by every sensor (points outside the grid: false).
  bool marked(const Vec3& p) const;
  // The same for one sensor's grid.
  bool marked(int sensor, const Vec3& p) const;
  // Voxels marked by every sensor, and the grid's size.
  long marked_count() const;
  long voxel_count() const { return static_cast<long>(nx_) * ny_ * nz_; }

 private:
  // Inclusive voxel index ranges of `box` clamped to the grid; false when it misses the grid.
  bool index_range(const Aabb& box, int lo[3], int hi[3]) const;
  bool voxel_of(const Vec3& p, int& i, int& j, int& k) const;
  // Per voxel column j0..j1: the z-range [z_lo, z_hi] of the hull's part in the column's y-slab
  // (within the slack; empty: z_lo > z_hi). A voxel of the column that meets the hull is in it.
  void slab_rows(const ConvexPolytope& hull, int j0, int j1, std::vector<double>& z_lo, std::vector<double>& z_hi) const;
  std::size_t row(int j, int k) const { return (static_cast<std::size_t>(k) * ny_ + j) * words_; }

  Config config_;
  Vec3 origin_;
  int nx_ = 0, ny_ = 0, nz_ = 0, words_ = 0;  // words_: 64-bit words per row along x
  std::vector<std::vector<std::uint64_t>> sensor_bits_;
  // Per sensor (marks run in parallel over the sensors): one hull's planes in the layout above.
  struct PlaneRows {
    std::vector<double> c, ny, nz, inv_nx;  // c: offset + slack + half-size |n|_1
    std::vector<double> t;                  // c - n_y y_c for the current column of rows
    std::vector<double> z_lo, z_hi;         // per voxel column of the hull's box (slab_rows)
  };
  std::vector<PlaneRows> scratch_;
  std::vector<std::uint64_t> all_;
};

}  // namespace cellwatch
