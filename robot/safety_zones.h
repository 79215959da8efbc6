// Safety zones z_n (paper, section C): every link with geometry, inflated by the safety margin, at
// each lookahead configuration, as convex polytopes in the world frame.
//
// The inflated link hulls are computed once (load time, qhull); per cycle each is copied and moved by
// its link pose, so generation does not allocate once the output has held as many zones.
#pragma once

#include <span>
#include <vector>

#include "kernels/convex_hull.h"
#include "kernels/convex_polytope.h"
#include "kernels/pose.h"
#include "robot/robot_model.h"
#include "robot/trajectory.h"

namespace cellwatch {

struct ZoneSource {
  int config = 0;  // index into the configurations the zones were generated for
  int link = 0;    // link index in the RobotModel
};

struct SafetyZones {
  std::vector<ConvexPolytope> zones;  // world frame
  std::vector<ZoneSource> sources;    // zones[i] is link sources[i].link at configuration sources[i].config
  // zones[i] is SafetyZoneGenerator::inflated_hull(sources[i].link) moved by X_WL[i]: a consumer that
  // can work on a link-frame polytope plus a pose (e.g. a GJK support function) may skip the copies.
  std::vector<Pose> X_WL;
  int size() const { return static_cast<int>(sources.size()); }
};

struct SafetyZoneOptions {
  double margin = 0.05;  // m: every zone contains its link's hull ⊕ B(margin)
  // m: allowed deviation of the link between samples of a swept zone (see swept_zone); the swept
  // zones use hulls inflated by margin + sweep_tolerance.
  double sweep_tolerance = 0.01;
  int max_sweep_samples = 256;
  // m: when > 0, zones are built from simplify_hull(link hull, simplify_tolerance) inflated by
  // margin + its deviation: still a superset of hull ⊕ B(margin), up to simplify_tolerance larger,
  // with 2-4x fewer vertices for mesh links at 1-2 cm (cheaper copies and GJK supports).
  double simplify_tolerance = 0;
  // Zones also for links that no joint moves (the base): they cannot hit anyone by moving, and a
  // base standing on the floor sits in every sensor's floor shadows, so by default they have none.
  bool static_links = false;
};

struct SweptZoneResult {
  HullStatus status = HullStatus::failed;
  int samples = 0;               // configurations the hull was built from (both ends included)
  double deviation_bound = 0;    // m: no point of the link strays further from its sampled positions
};

class SafetyZoneGenerator {
 public:
  // Inflates every geometry link's hull by options.margin (and by margin + sweep_tolerance for swept
  // zones). The model must outlive the generator. Throws ConfigError when an inflation fails or an
  // option is out of range.
  SafetyZoneGenerator(const RobotModel& model, const SafetyZoneOptions& options);

  const RobotModel& model() const { return *model_; }
  const SafetyZoneOptions& options() const { return options_; }
  // The inflated hull of a geometry link in its link frame (empty for links without geometry).
  const ConvexPolytope& inflated_hull(int link) const { return inflated_[link]; }
  // Every point of a zone is within margin + this of the link's hull (see inflate(), simplify_hull()).
  double excess_bound() const { return excess_bound_; }

  // The links that get zones: geometry links, without the static ones unless options.static_links.
  std::span<const int> zone_links() const { return zone_links_; }

  // One zone per zone link per configuration, configuration-major (configuration k's zones are
  // contiguous, links in zone_links() order). Never throws; allocation-free once `out`
  // has held this many zones. Zones for configurations with non-finite joint values are empty
  // polytopes (callers must treat an empty zone as unsafe, not as free space) with a NaN pose.
  // With transform_polytopes false only sources and X_WL are written (zones is left empty): the
  // inflated hulls have ~1000 vertices each for mesh robots, so the copies dominate the cost.
  void generate(const JointConfigurations& configs, const Pose& X_WB, SafetyZones& out,
                bool transform_polytopes = true);

  // A zone containing every point within `margin` of the link while the joints move linearly from
  // qa to qb. Joint-space interpolation moves a link point along a curve c(s), s in [0, 1], not a
  // straight line, so the hull of the two end poses can miss the middle of the motion. Bounds from
  // the joint deltas and the chain (rho_j: distance bound from joint j's axis to the link, from the
  // chain's offsets, prismatic strokes and the link's hull radius):
  //   |c'|  <= V = sum_j |dq_j| rho_j  (|dq_j| for prismatic joints),
  //   |c''| <= A = 3 V W,  W = sum of |dq_j| over revolute joints.
  // With m equal steps the link is sampled at m + 1 configurations; the hull of the sampled link
  // hulls contains every chord between consecutive samples, and a point's curve stays within
  // min(V / (2m), A / (8 m^2)) of its chord. m is the smallest count that brings this under
  // sweep_tolerance, and the hull is built over the link hulls inflated by margin + sweep_tolerance:
  // a superset of (swept link) ⊕ B(margin). Status `failed` (empty `out`) when more than
  // max_sweep_samples would be needed or a value is not finite. Not allocation-free (qhull); costs
  // one qhull call over (m + 1) x ~1000 points for mesh links.
  SweptZoneResult swept_zone(int link, std::span<const double> qa, std::span<const double> qb, const Pose& X_WB,
                             ConvexPolytope& out);

 private:
  const RobotModel* model_;
  SafetyZoneOptions options_;
  double excess_bound_ = 0;
  std::vector<int> zone_links_;
  std::vector<ConvexPolytope> inflated_;        // per link, margin
  std::vector<ConvexPolytope> inflated_sweep_;  // per link, margin + sweep_tolerance
  std::vector<Pose> X_WL_;                      // scratch
  std::vector<double> q_;                       // scratch
  std::vector<Vec3> points_;                    // scratch for swept hulls
};

}  // namespace cellwatch
