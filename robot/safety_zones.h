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
#include "kernels/hull_template.h"
#include "kernels/pose.h"
#include "kernels/quick_hull.h"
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
  // From generate_swept(), zones of configurations k >= 1 are swept hulls, not moved copies; X_WL
  // is then the link's pose at configuration k.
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

  // Zones that cover the motion continuously, in generate()'s order: configuration 0's zones as
  // generate() makes them (the robot now), and for every k >= 1 a zone covering the joint-linear
  // motion from configuration k - 1 to k, so no point between two lookahead samples is left
  // unchecked: when no point of the link travels more than 2 sweep_tolerance in the step, the
  // link's margin + sweep_tolerance hull at configuration k (and at configuration 0 for the first
  // step) - every point stays within the tolerance of one of the two samples; otherwise the swept
  // zone (swept_zone()), all links of one step sharing the sample count (the largest any of them
  // needs). Hulls by QuickHull (qhull only should it fail): allocation-free once warmed up.
  // Returns the index of the first zone whose sweep failed (too many samples, or not finite; its
  // zone is empty, which callers must treat as unsafe), or -1.
  // Each zone slot keeps the structure of its last swept hull (kernels/hull_template.h): when the
  // lookahead window has moved little since the last call, the slot's new points usually keep the
  // same hull, which a refit certifies at a fraction of a QuickHull's cost (same contract).
  // The steps k >= 1 are built in parallel (TBB, in the caller's arena); the result does not
  // depend on the threads.
  int generate_swept(const JointConfigurations& configs, const Pose& X_WB, SafetyZones& out);
  // Of the last generate_swept(): swept hulls built, and how many of them were certified refits.
  int last_swept_hulls() const { return swept_hulls_; }
  int last_refitted_hulls() const { return refitted_hulls_; }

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
  // max_sweep_samples would be needed or a value is not finite. One hull over (m + 1) x ~1000 points
  // for mesh links (72 for boxes).
  SweptZoneResult swept_zone(int link, std::span<const double> qa, std::span<const double> qb, const Pose& X_WB,
                             ConvexPolytope& out);

 private:
  // generate() with the polytopes of the first `moved_configs` configurations only (0: no zones).
  void place(const JointConfigurations& configs, const Pose& X_WB, SafetyZones& out, int moved_configs);
  // Scratch of one lookahead step: generate_swept() builds its steps in parallel, each with its own
  // (the same one for the same step every call, so none allocates once warmed up).
  struct StepScratch {
    std::vector<Pose> link_poses;    // X_WL of one configuration
    std::vector<double> q;
    std::vector<Pose> sample_poses;  // link poses per sweep sample
    std::vector<Vec3> points;        // the link's hulls at the samples
    std::vector<double> step_speed;  // per zone link, V of the step
    HullTemplate::Columns columns;
    QuickHull quick_hull;
    int swept = 0, refitted = 0, first_failed = -1;
  };

  // The sweep's sample count m for the link (0 when a value is not finite or more than
  // max_sweep_samples would be needed) and the deviation bound it leaves.
  // speed_bound (optional): V, the bound on how far any link point travels in the motion.
  int sweep_steps(int link, std::span<const double> qa, std::span<const double> qb, double& deviation,
                  double* speed_bound = nullptr) const;
  // s.points: the link's margin + sweep_tolerance hull at the m + 1 sampled poses (link_poses of
  // sample i at s.sample_poses[i * link_count]).
  void sweep_points(StepScratch& s, int link, int m) const;
  // The hull of s.points: QuickHull, qhull should it fail.
  static HullStatus hull_of_points(StepScratch& s, ConvexPolytope& out);
  // generate_swept()'s zones of configuration k >= 1 (zone z's template into templates_[z]).
  void sweep_step(const JointConfigurations& configs, const Pose& X_WB, int k, SafetyZones& out);
  // generate_swept()'s hull for zone z: a certified refit of one of the last call's hulls when one
  // fits, else hull_of_points(); templates_[z] ends up holding the hull's structure.
  HullStatus reused_sweep_hull(StepScratch& s, int link, int m, int z, int per_config, ConvexPolytope& out);
  // s.sample_poses for m equal steps from qa to qb.
  void sample_motion(StepScratch& s, std::span<const double> qa, std::span<const double> qb, const Pose& X_WB,
                     int m) const;

  const RobotModel* model_;
  SafetyZoneOptions options_;
  double excess_bound_ = 0;
  std::vector<int> zone_links_;
  std::vector<ConvexPolytope> inflated_;        // per link, margin
  std::vector<ConvexPolytope> inflated_sweep_;  // per link, margin + sweep_tolerance
  std::vector<Pose> X_WL_;                      // scratch of generate()
  std::vector<StepScratch> steps_;              // per configuration step of generate_swept()
  StepScratch single_;                          // swept_zone()'s
  // Per zone of generate_swept(): this call's hull structures, and the last call's, which the
  // parallel steps read while they write this call's. A zone not swept keeps the one it had.
  std::vector<HullTemplate> templates_, last_templates_;
  std::vector<unsigned char> swept_now_;  // per zone: swept in this call
  int swept_hulls_ = 0, refitted_hulls_ = 0;
};

}  // namespace cellwatch
