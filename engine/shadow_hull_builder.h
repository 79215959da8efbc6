// Step A3 for one segment: the convex hull of everything its pixels may hide inside the clip box.
//
// Points fed to the hull:
//  - near points: every footprint corner of the segment's pixels, at the smallest (pulled) depth of
//    the segment pixels sharing that corner, on the corner's ray. For planar depth the footprint's
//    cap is then exactly planar; for radial depth the chord through the corners lies nearer than
//    the spherical cap, so either way each pixel's footprint pyramid beyond its depth is covered;
//  - far points: where the segment's rays leave the clip box, bounded exactly and cheaply as the
//    vertices of the back-facing box faces of (cone over the segment's footprint) ∩ (clip box),
//    the cone being spanned by the 2D convex hull of the footprint corners in the image; each such
//    face is the box face's rectangle clipped by the cone's side planes (a 2-D clip per face).
// Every ray of every footprint enters the hull at or before its measured surface and stays in it
// up to the box exit, so the hull contains each pixel's shadow inside the box (see DESIGN.md).
//
// Point reduction (exact, optional): corner rays of one image row (or column) lie in one plane
// through the optical centre. In that plane, a near point lying behind the chord between two
// other near points of the row — on the far side from the centre — is inside the hull of those two
// and of its own box exit, so it can be dropped. A monotone-chain pass per row and then per column
// keeps only the near-side convex chains: flat and concave surfaces shrink to their outline.
// Points are dropped only when their ray meets the box and they lie before its exit (the premise of
// the argument). Slack: a point within `reduction_epsilon` in front of a chord (in depth along the
// optical axis) counts as on it. The test runs in the plane's projective coordinates (t, w): t the
// ray's x/z (y/z for a column), w = 1/z of the point; the map (x, z) -> (x/z, 1/z) takes lines to
// lines and "farther from the centre" to "smaller w", so "behind the chord" is a 1-D test on w
// against the linear interpolation in t: three products per step, and the 3-D near points are formed
// only for the corners that survive both passes.
//
// Slack (optional, per build): every kept near point is pulled `pull` nearer along its ray (a
// depth value), and a near point within half that (in z: at least pull / 2 times the smallest z
// per unit of depth value) in front of the chord between two near points its row's (or column's)
// reduction keeps is dropped too. Each pass tests the dropped points against the chord of the
// points it keeps, so the drift does not add up along a line: a point dropped by the row pass lies
// at most the slack in front of a chord of points the column pass drops at most the slack in front
// of chords of kept points, and the pull puts all of them behind (the chord of two pulled points
// lies at least the pull nearer than theirs in z: 1 / z is convex in the pull). So the hull holds
// every pixel's shadow still, with fewer points, and lies within the exact hull of the near
// depths less `pull`. A segment with a near depth of `pull` or less is built without it.
//
// Min-pooled blocks (high-resolution sensors): the image is tiled into k x k pixel blocks, aligned
// to the image; a block stands for its segment pixels as one large pixel whose near depth is the
// smallest of theirs and whose footprint is the block's (the union of its pixels' footprints). Each
// pixel's footprint pyramid beyond its depth lies in its block's pyramid beyond the block's
// depth, so the near points at block corners make a superset hull, with k^2 times fewer points
// than at pixel corners. The far points stay at pixel resolution (the cone over the pixels'
// footprint outline). The cost: near caps reach up to k - 1 pixels past the segment's outline and
// start at the block's nearest pixel. Segmentation, speck removal and footprint dilation keep the
// full resolution, so pooling changes no pixel's detection, only how tight its hull is.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "kernels/aabb.h"
#include "kernels/convex_hull.h"
#include "kernels/convex_hull_2d.h"
#include "kernels/convex_polytope.h"
#include "kernels/intersect.h"
#include "kernels/quick_hull.h"
#include "kernels/segment_labels.h"
#include "sensors/sensor.h"

namespace cellwatch {

// Inclusive pixel rectangle.
struct PixelBox {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
};

class ShadowHullBuilder {
 public:
  struct Config {
    bool reduce_points = true;
    double reduction_epsilon = 1e-7;  // metres, see above
    // Block side k in pixels; 0: automatic, k = round(width / auto_block_columns), at least 1
    // (160x120: 1, 640x480: 2). k = 4 at 640x480 costs about 20 % less CPU than k = 2 but made one
    // more cycle of 60 unsafe in the paper cell at 640x480 (README "Performance"); k = 2 none.
    int block = 0;
    int auto_block_columns = 320;
  };

  // Precomputes corner rays (double precision) and their exits from `clip_box`.
  ShadowHullBuilder(const Sensor& sensor, const Aabb& clip_box, const Config& config);
  // A copy shares the corner rays and has scratch of its own: copies build in parallel.
  ShadowHullBuilder(const ShadowHullBuilder&) = default;

  // Builds the hull of segment `label` of `labels` (width x height, row-major), whose pixels lie in
  // `box`. near_depth[p] is where pixel p's occupied interval starts, as a depth value in the
  // sensor's convention (already pulled towards the sensor by the noise margin; 0 puts the start
  // at the optical centre). Reuses `out`.
  HullStatus build(const std::int32_t* labels, const float* near_depth, std::int32_t label, const PixelBox& box,
                   ConvexPolytope& out, double pull = 0);
  // The same from the segment's pixel runs (Labeller::runs: by row, left to right), which spares
  // the scan of its bounding box.
  HullStatus build(std::span<const PixelRun> runs, const float* near_depth, const PixelBox& box, ConvexPolytope& out,
                   double pull = 0);

  // Points given to the hull by the last build() (after reduction), for tests and statistics.
  int last_point_count() const { return static_cast<int>(points_.size()); }
  std::span<const Vec3> last_points() const { return points_; }
  // Builds whose own hull (kernels/quick_hull.h) failed and qhull (convex_hull) stood in.
  long qhull_fallbacks() const { return qhull_fallbacks_; }
  int last_near_count_before_reduction() const { return near_before_reduction_; }
  int block() const { return block_; }

 private:
  // Smallest near depth per block of the segment box (block_depth_), each pixel row's extent (row_lo_,
  // row_hi_) and whether a pixel starts at the optical centre: the one pass over the pixels.
  bool pool(std::span<const PixelRun> runs, const float* near_depth, const PixelBox& box);
  // One monotone-chain pass over the kept near points of one corner row (or column) of the
  // current segment box.
  // With slack_z > 0, then drops the chain's points within slack_z (in z) in front of the chord
  // between the points it keeps.
  void reduce_line(bool along_rows, int fixed, int count, double slack_z);
  void add_far_points(const PixelBox& box);
  HullStatus hull_of_points(ConvexPolytope& out);

  const Sensor& sensor_;
  Aabb clip_box_;
  Config config_;
  int block_ = 1;           // pixels per block side
  int corner_columns_ = 0;  // block corners per image row
  // Per block corner (pixel corner (min(k i, width), min(k j, height))). Fixed for the sensor and
  // shared by a builder's copies (one per thread builds the same sensor's hulls in parallel).
  struct CornerRays {
    std::vector<Vec3> dir_S;         // unit corner rays, sensor frame (double precision)
    std::vector<double> factor;      // range per metre of depth, per corner
    std::vector<double> exit_depth;  // depth value where the corner ray leaves the box; NaN: misses
    std::vector<double> t, s;        // the ray's x/z and y/z: abscissae along rows and columns
    std::vector<double> z_factor;    // z_S of the near point per unit of depth value
  };
  std::shared_ptr<const CornerRays> corners_;
  bool monotone_abscissae_ = true;
  double min_z_factor_ = 0;  // the smallest corner z_factor: z per unit of depth value
  ConvexPolytope box_polytope_;
  std::vector<bool> back_facing_;          // per box face (ConvexPolytope::box order): rays exit here

  // Scratch, reused per build.
  std::vector<double> block_depth_;        // over the segment box's blocks; +inf: no segment pixel
  std::vector<int> row_lo_, row_hi_;       // per pixel row of the segment box; -1: none
  std::vector<PixelRun> runs_;             // build() from labels: the segment's runs
  std::vector<double> corner_depth_;       // over the segment box's block corners; +inf unused
  std::vector<unsigned char> keep_;        // per corner of the segment box: kKept, kRemovable bits
  std::vector<double> inv_z_;              // 1 / z_S of the near point per kept corner of the segment box
  PixelBox box_;                           // the segment box of the current build, in blocks
  int box_corner_columns_ = 0;
  std::vector<size_t> chain_;
  std::vector<Vec3> points_;
  std::vector<Point2> footprint_;          // footprint outline per corner row, image coordinates
  std::vector<int> hull2d_;                // its 2-D hull
  std::vector<unsigned char> far_mark_;   // per box vertex: already a far point (the fallback)
  std::vector<Plane> cone_planes_;         // the cone's side planes, world frame
  std::vector<Vec3> polygon_, polygon_out_;  // a back-facing box face clipped by them
  QuickHull hull_;
  int near_before_reduction_ = 0;
  long qhull_fallbacks_ = 0;
};

}  // namespace cellwatch
