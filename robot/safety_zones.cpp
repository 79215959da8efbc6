#include "robot/safety_zones.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sensors/config_error.h"

namespace cellwatch {

SafetyZoneGenerator::SafetyZoneGenerator(const RobotModel& model, const SafetyZoneOptions& options)
    : model_(&model), options_(options) {
  if (!(options.margin >= 0) || !std::isfinite(options.margin))
    throw ConfigError("safety margin must be finite and >= 0, got " + std::to_string(options.margin));
  if (!(options.sweep_tolerance > 0) || !std::isfinite(options.sweep_tolerance))
    throw ConfigError("sweep tolerance must be finite and > 0, got " + std::to_string(options.sweep_tolerance));
  if (options.max_sweep_samples < 1)
    throw ConfigError("max_sweep_samples must be >= 1, got " + std::to_string(options.max_sweep_samples));
  if (!(options.simplify_tolerance >= 0) || !std::isfinite(options.simplify_tolerance))
    throw ConfigError("simplify tolerance must be finite and >= 0, got " + std::to_string(options.simplify_tolerance));
  inflated_.resize(model.link_count());
  inflated_sweep_.resize(model.link_count());
  for (const int l : model.geometry_links()) {
    bool moves = false;  // some movable joint on the chain from the root
    for (int link = l; model.link(link).parent_joint >= 0 && !moves;) {
      const Joint& j = model.joint(model.link(link).parent_joint);
      moves = j.movable();
      link = j.parent_link;
    }
    if (moves || options.static_links) zone_links_.push_back(l);
  }
  const double cover = unit_ball_cover(kInflationSubdivisions).circumradius;
  excess_bound_ = inflation_excess_bound(options.margin);
  for (const int l : model.geometry_links()) {
    const std::string where = model.source() + ": link '" + model.link(l).name + "': ";
    ConvexPolytope simplified;
    double deviation = 0;
    if (options.simplify_tolerance > 0) {
      const HullStatus status = simplify_hull(model.link(l).hull, options.simplify_tolerance, simplified, deviation);
      if (status != HullStatus::ok && status != HullStatus::thickened)
        throw ConfigError(where + "simplifying its hull failed (" + to_string(status) + ")");
      excess_bound_ = std::max(excess_bound_, (options.margin + deviation) * cover - options.margin);
    }
    const ConvexPolytope& base = options.simplify_tolerance > 0 ? simplified : model.link(l).hull;
    for (auto [margin, out] : {std::pair{options.margin + deviation, &inflated_[l]},
                               std::pair{options.margin + deviation + options.sweep_tolerance, &inflated_sweep_[l]}}) {
      const HullStatus status = inflate(base, margin, *out);
      if (status != HullStatus::ok && status != HullStatus::thickened)
        throw ConfigError(where + "inflating its hull by " + std::to_string(margin) + " m failed (" +
                          to_string(status) + ")");
    }
  }
  X_WL_.resize(model.link_count());
}

void SafetyZoneGenerator::generate(const JointConfigurations& configs, const Pose& X_WB, SafetyZones& out,
                                   bool transform_polytopes) {
  place(configs, X_WB, out, transform_polytopes ? configs.count() : 0);
}

void SafetyZoneGenerator::place(const JointConfigurations& configs, const Pose& X_WB, SafetyZones& out,
                                int moved_configs) {
  const std::span<const int> links = zone_links_;
  const int n = configs.count() * static_cast<int>(links.size());
  out.zones.resize(moved_configs > 0 ? n : 0);
  out.sources.resize(n);
  out.X_WL.resize(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Pose invalid{Mat3{{{nan, nan, nan}, {nan, nan, nan}, {nan, nan, nan}}}, {nan, nan, nan}};
  int z = 0;
  for (int k = 0; k < configs.count(); ++k) {
    const auto q = configs[k];
    const bool finite = std::all_of(q.begin(), q.end(), [](double v) { return std::isfinite(v); });
    if (finite) model_->link_poses(q, X_WB, X_WL_);
    for (const int l : links) {
      out.sources[z] = {k, l};
      out.X_WL[z] = finite ? X_WL_[l] : invalid;
      if (k < moved_configs) {
        ConvexPolytope& zone = out.zones[z];
        if (finite) {
          zone = inflated_[l];  // copy-assignment reuses the zone's capacity
          zone.transform(X_WL_[l]);
        } else {
          zone.clear();
        }
      }
      ++z;
    }
  }
}

int SafetyZoneGenerator::sweep_steps(int link, std::span<const double> qa, std::span<const double> qb,
                                     double& deviation, double* speed_bound) const {
  for (int j = 0; j < model_->dof(); ++j)
    if (!std::isfinite(qa[j]) || !std::isfinite(qb[j])) return 0;
  // Bounds along the path s in [0, 1], walking from the link to the root: `reach` bounds the
  // distance of a link point from the current joint frame's origin (on the joint's axis).
  // speed V >= |dc/ds| of any link point c; turn W = sum of revolute |dq| bounds the rotation rate.
  double reach = model_->link(link).hull_radius;
  double speed = 0, turn = 0;
  for (int jt = model_->link(link).parent_joint; jt >= 0; jt = model_->link(model_->joint(jt).parent_link).parent_joint) {
    const Joint& j = model_->joint(jt);
    reach += norm(j.child_offset.t);
    if (j.movable()) {
      const double dq = std::fabs(qb[j.q_index] - qa[j.q_index]);
      if (j.type == JointType::prismatic) {
        speed += dq;
        reach += std::max(std::fabs(qa[j.q_index]), std::fabs(qb[j.q_index]));
      } else {
        speed += dq * reach;
        turn += dq;
      }
    }
    reach += norm(j.origin.t);
  }
  // Between samples h = 1/m apart a point strays from its sampled positions by at most V h / 2 (arc
  // length), and from the chord between them (inside the hull of the two sampled link hulls) by at
  // most A h^2 / 8 with A = 3 V W >= |d2c/ds2|. Take the m that meets the tolerance first.
  if (speed_bound) *speed_bound = speed;
  const double tol = options_.sweep_tolerance;
  const double accel = 3 * speed * turn;
  const double steps = std::max(1.0, std::min(std::ceil(speed / (2 * tol)), std::ceil(std::sqrt(accel / (8 * tol)))));
  if (!(steps <= options_.max_sweep_samples - 1)) return 0;
  const int m = static_cast<int>(steps);
  deviation = std::min(speed / (2 * m), accel / (8.0 * m * m));
  return m;
}

void SafetyZoneGenerator::sample_motion(StepScratch& s, std::span<const double> qa, std::span<const double> qb,
                                        const Pose& X_WB, int m) const {
  const int links = model_->link_count();
  s.q.resize(model_->dof());
  s.link_poses.resize(links);
  s.sample_poses.resize(static_cast<size_t>(m + 1) * links);
  for (int i = 0; i <= m; ++i) {
    const double t = static_cast<double>(i) / m;
    for (int j = 0; j < model_->dof(); ++j) s.q[j] = qa[j] + t * (qb[j] - qa[j]);
    model_->link_poses(s.q, X_WB, s.link_poses);
    std::copy(s.link_poses.begin(), s.link_poses.end(), s.sample_poses.begin() + static_cast<std::ptrdiff_t>(i) * links);
  }
}

void SafetyZoneGenerator::sweep_points(StepScratch& s, int link, int m) const {
  const ConvexPolytope& shape = inflated_sweep_[link];
  const int links = model_->link_count();
  s.points.clear();
  for (int i = 0; i <= m; ++i)
    for (const Vec3& v : shape.vertices()) s.points.push_back(s.sample_poses[static_cast<size_t>(i) * links + link] * v);
}

HullStatus SafetyZoneGenerator::hull_of_points(StepScratch& s, ConvexPolytope& out) {
  const HullStatus status = s.quick_hull.build(s.points, out);
  if (status == HullStatus::ok || status == HullStatus::thickened) return status;
  return convex_hull(s.points, out);  // the reference hull, should the own one ever fail
}

HullStatus SafetyZoneGenerator::reused_sweep_hull(StepScratch& s, int link, int m, int z, int per_config,
                                                  ConvexPolytope& out) {
  sweep_points(s, link, m);
  ++s.swept;
  // Room for any hull of these points (at most 2n - 4 triangles), so a zone never grows later.
  const int n = static_cast<int>(s.points.size());
  out.reserve(n, 2 * n, 6 * n);
  // Candidates: the window moves by 1/15 s = 1.33 lookahead steps per cycle of the paper cell, so
  // the last call's next slots hold the nearest motions, then this slot's own (87 % of the paper
  // cycle's swept hulls are refits). Only the last call's hulls: a first call builds every hull.
  HullTemplate& own = templates_[z];
  own.reserve(n);
  for (const int c : {z + per_config, z + 2 * per_config, z}) {
    if (c >= static_cast<int>(last_templates_.size()) || !last_templates_[c].refit(s.points, out, s.columns)) continue;
    own = last_templates_[c];  // copy-assignment within the reserved capacity
    ++s.refitted;
    return HullStatus::ok;
  }
  const HullStatus status = hull_of_points(s, out);
  if (status != HullStatus::ok || !own.record(s.points, out)) own.clear();
  return status;
}

void SafetyZoneGenerator::sweep_step(const JointConfigurations& configs, const Pose& X_WB, int k, SafetyZones& out) {
  StepScratch& s = steps_[k];
  s.swept = s.refitted = 0;
  s.first_failed = -1;
  const int per_config = static_cast<int>(zone_links_.size());
  s.step_speed.resize(per_config);
  const double tol = options_.sweep_tolerance;
  // A link whose points move at most 2 tol in this step stays within tol of one of the two
  // samples (arc length V / 2 to the nearer end): the two samples' hulls inflated by margin +
  // tol cover it without a hull. Otherwise the hull over m + 1 samples (m shared by the step).
  int m = 1;
  bool ok = true;
  for (int i = 0; i < per_config; ++i) {
    double deviation = 0;
    const int steps = sweep_steps(zone_links_[i], configs[k - 1], configs[k], deviation, &s.step_speed[i]);
    ok = ok && steps > 0;
    m = std::max(m, steps);
  }
  bool sampled = false;
  for (int i = 0; i < per_config; ++i) {
    const int z = k * per_config + i, l = zone_links_[i];
    HullStatus status = HullStatus::failed;
    if (ok && s.step_speed[i] <= 2 * tol) {
      out.zones[z] = inflated_sweep_[l];  // copy-assignment reuses the capacity
      out.zones[z].transform(out.X_WL[z]);
      if (k == 1) {  // configuration 0's zone must reach margin + tol too
        out.zones[i] = inflated_sweep_[l];
        out.zones[i].transform(out.X_WL[i]);
      }
      status = HullStatus::ok;
    } else if (ok) {
      if (!sampled) sample_motion(s, configs[k - 1], configs[k], X_WB, m);
      sampled = true;
      status = reused_sweep_hull(s, l, m, z, per_config, out.zones[z]);
      swept_now_[z] = 1;
    }
    if (status != HullStatus::ok && status != HullStatus::thickened) {
      out.zones[z].clear();
      if (s.first_failed < 0) s.first_failed = z;
    }
  }
}

int SafetyZoneGenerator::generate_swept(const JointConfigurations& configs, const Pose& X_WB, SafetyZones& out) {
  // Configuration 0's zones as generate() makes them, the sources and end poses of the others
  // (whose zones the steps write, every one).
  place(configs, X_WB, out, 1);
  const int count = configs.count();
  const size_t zones = out.zones.size();
  templates_.swap(last_templates_);  // the last call's, read by every step of this one
  templates_.resize(zones);          // allocates only when the zone count grows
  last_templates_.resize(zones);
  swept_now_.assign(zones, 0);
  if (static_cast<int>(steps_.size()) < count) steps_.resize(count);
  // One step per task: a step's cost is its links' hulls, and a fixed assignment of scratch to
  // steps keeps the sizes (and so the allocations) independent of the threads.
  if (count > 1)
    tbb::parallel_for(
        tbb::blocked_range<int>(1, count, 1),
        [&](const tbb::blocked_range<int>& r) {
          for (int k = r.begin(); k < r.end(); ++k) sweep_step(configs, X_WB, k, out);
        },
        tbb::simple_partitioner());
  int first_failed = -1;
  swept_hulls_ = refitted_hulls_ = 0;
  for (int k = 1; k < count; ++k) {
    swept_hulls_ += steps_[k].swept;
    refitted_hulls_ += steps_[k].refitted;
    if (first_failed < 0) first_failed = steps_[k].first_failed;
  }
  // A zone not swept keeps the structure it had: the last call's copy (no step reads them now).
  for (size_t z = 0; z < zones; ++z)
    if (!swept_now_[z]) std::swap(templates_[z], last_templates_[z]);
  return first_failed;
}

SweptZoneResult SafetyZoneGenerator::swept_zone(int link, std::span<const double> qa, std::span<const double> qb,
                                                const Pose& X_WB, ConvexPolytope& out) {
  SweptZoneResult result;
  out.clear();
  if (inflated_sweep_[link].empty()) {
    result.status = HullStatus::empty_input;
    return result;
  }
  const int m = sweep_steps(link, qa, qb, result.deviation_bound);
  if (m == 0) return result;
  sample_motion(single_, qa, qb, X_WB, m);
  result.samples = m + 1;
  sweep_points(single_, link, m);
  result.status = hull_of_points(single_, out);
  if (result.status != HullStatus::ok && result.status != HullStatus::thickened) out.clear();
  return result;
}

}  // namespace cellwatch
