#include "bench/peer_pipeline.h"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "robot/robot_model.h"
#include "robot/robot_scene.h"
#include "robot/safety_zones.h"
#include "sensors/config_error.h"
#include "sensors/raycast_scene.h"

namespace cellwatch {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The part of the segment a -> b inside the box (slab clipping); false when it misses the box.
bool clip_segment(const Aabb& box, const Vec3& a, const Vec3& b, Vec3& out_a, Vec3& out_b) {
  double t0 = 0, t1 = 1;
  const double p0[3] = {a.x, a.y, a.z}, d[3] = {b.x - a.x, b.y - a.y, b.z - a.z};
  const double lo[3] = {box.min.x, box.min.y, box.min.z}, hi[3] = {box.max.x, box.max.y, box.max.z};
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (p0[k] < lo[k] || p0[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - p0[k]) / d[k], tb = (hi[k] - p0[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  out_a = a + t0 * (b - a);
  out_b = a + t1 * (b - a);
  return true;
}

fcl::Transform3d to_fcl(const Pose& X) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) tf.linear()(r, c) = X.R.m[r][c];
  tf.translation() = Eigen::Vector3d(X.t.x, X.t.y, X.t.z);
  return tf;
}

std::shared_ptr<fcl::Convexd> to_fcl(const ConvexPolytope& p) {
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>();
  for (const Vec3& v : p.vertices()) vertices->emplace_back(v.x, v.y, v.z);
  auto faces = std::make_shared<std::vector<int>>();
  for (int f = 0; f < p.face_count(); ++f) {
    const auto face = p.face(f);
    faces->push_back(static_cast<int>(face.size()));
    faces->insert(faces->end(), face.begin(), face.end());
  }
  return std::make_shared<fcl::Convexd>(vertices, p.face_count(), faces);
}

}  // namespace

struct PeerPipeline::Impl {
  Config config;
  std::vector<Sensor> sensors;
  std::vector<SensorStage::Config> stages;  // per sensor: the known margin is the self filter's padding
  std::shared_ptr<const RobotModel> robot;
  Pose X_WB;
  std::unique_ptr<RobotScene> robot_scene;
  std::vector<DepthImage> static_depth, virtual_depth;  // known objects (rendered once); robot + them
  std::vector<IdImage> static_ids, virtual_ids;
  std::vector<std::vector<float>> padded;  // per sensor: the padded model's range per pixel (+inf: none)
  std::vector<float> row_min;
  std::unique_ptr<SafetyZoneGenerator> zone_generator;
  std::vector<std::shared_ptr<fcl::Convexd>> link_convex;  // per link (null: no zone), link frame
  JointConfigurations configurations;
  SafetyZones zones;
  std::shared_ptr<octomap::OcTree> tree;
  octomap::Pointcloud cloud;
  octomap::KeySet free_keys, free_ends;
  octomap::KeyRay ray;
  Result result;

  Impl(Config c, const EngineConfig& e) : config(c) {
    if (!(config.resolution > 0)) throw ConfigError("peer: resolution must be > 0");
    if (!e.robot) throw ConfigError("peer: needs a robot (its zones are what the distances are measured from)");
    for (const Sensor::Config& s : e.sensors) sensors.emplace_back(s);
    const size_t n = sensors.size();
    if (e.sensor_stages.size() != 1 && e.sensor_stages.size() != n)
      throw ConfigError("peer: sensor_stages must hold one entry or one per sensor");
    for (size_t i = 0; i < n; ++i) stages.push_back(e.sensor_stages[e.sensor_stages.size() == 1 ? 0 : i]);
    robot = e.robot;
    X_WB = e.X_WB;
    robot_scene = std::make_unique<RobotScene>(*robot, X_WB);
    virtual_depth.resize(n);
    virtual_ids.resize(n);
    padded.resize(n);
    if (!e.known_objects.empty()) {
      RaycastScene scene;
      for (size_t k = 0; k < e.known_objects.size(); ++k) {
        const KnownObject& o = e.known_objects[k];
        if (!scene.set_pose(o.shape.add_to(scene, robot->link_count() + static_cast<int>(k)), o.X_WO))
          throw ConfigError("peer: known object " + o.name + ": the pose is not a rigid transform");
      }
      scene.commit();
      static_depth.resize(n);
      static_ids.resize(n);
      for (size_t i = 0; i < n; ++i) scene.render(sensors[i], static_depth[i], static_ids[i]);
    }
    zone_generator = std::make_unique<SafetyZoneGenerator>(
        *robot, SafetyZoneOptions{.margin = e.safety_margin, .static_links = e.static_link_zones});
    link_convex.resize(static_cast<size_t>(robot->link_count()));
    for (const int l : zone_generator->zone_links()) link_convex[static_cast<size_t>(l)] = to_fcl(zone_generator->inflated_hull(l));
    tree = std::make_shared<octomap::OcTree>(config.resolution);
  }

  // The robot and the known objects at q in sensor i's virtual image (the nearer surface wins).
  void render_known(size_t i) {
    robot_scene->render(sensors[i], virtual_depth[i], virtual_ids[i]);
    if (static_depth.empty()) return;
    auto& d = virtual_depth[i].pixels;
    const auto& sd = static_depth[i].pixels;
    for (size_t p = 0; p < d.size(); ++p)
      if (!std::isnan(sd[p]) && !(d[p] <= sd[p])) d[p] = sd[p];
  }

  // MoveIt's self filter renders the robot padded: a pixel is the robot's (or in its shadow) when it
  // lies at or behind the padded model. Here the padded model's depth is the virtual image's nearest
  // range within the padding's footprint (a separable min filter over a window that covers the
  // padding at the robot's nearest range), pulled towards the sensor by the padding. Padding: the
  // sensor's known margin (noise and calibration error), as cellwatch's robot split uses.
  void pad_virtual(size_t i) {
    const Sensor& s = sensors[i];
    const SensorStage::Config& st = stages[i];
    const RayGrid& rays = s.center_rays();
    const int w = s.width(), h = s.height();
    auto& d = virtual_depth[i].pixels;
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t p = 0; p < d.size(); ++p)
      if (!std::isnan(d[p])) {
        const double r = d[p] * rays.range_factor[p];
        d[p] = static_cast<float>(r);  // ranges from here on
        nearest = std::min(nearest, r);
      }
    padded[i].assign(d.size(), std::numeric_limits<float>::infinity());
    if (!std::isfinite(nearest)) return;
    const double pad = st.known_margin + st.known_margin_per_m * nearest;
    const int rx = std::min(64, static_cast<int>(std::ceil(pad * s.intrinsics().fx / std::max(nearest, 1e-3))));
    const int ry = std::min(64, static_cast<int>(std::ceil(pad * s.intrinsics().fy / std::max(nearest, 1e-3))));
    row_min.assign(d.size(), std::numeric_limits<float>::infinity());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float m = std::numeric_limits<float>::infinity();
        for (int k = std::max(0, x - rx); k <= std::min(w - 1, x + rx); ++k) {
          const float v = d[static_cast<size_t>(y) * w + k];
          if (v < m) m = v;  // NaN never wins
        }
        row_min[static_cast<size_t>(y) * w + x] = m;
      }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float m = std::numeric_limits<float>::infinity();
        for (int k = std::max(0, y - ry); k <= std::min(h - 1, y + ry); ++k) m = std::min(m, row_min[static_cast<size_t>(k) * w + x]);
        if (std::isfinite(m)) m -= static_cast<float>(st.known_margin + st.known_margin_per_m * m);
        padded[i][static_cast<size_t>(y) * w + x] = m;
      }
  }

  // Frees the ray's part inside the crop box (MoveIt clears rays to the robot's own points too).
  void add_free_ray(const Vec3& origin, const Vec3& end) {
    octomap::OcTreeKey end_key;  // one ray per end cell, as insertPointCloud's discretize
    if (tree->coordToKeyChecked(octomap::point3d(static_cast<float>(end.x), static_cast<float>(end.y), static_cast<float>(end.z)), end_key) &&
        !free_ends.insert(end_key).second)
      return;
    Vec3 a = origin, b = end;
    if (!config.crop.empty() && !clip_segment(config.crop, origin, end, a, b)) return;
    if (tree->computeRayKeys(octomap::point3d(static_cast<float>(a.x), static_cast<float>(a.y), static_cast<float>(a.z)),
                             octomap::point3d(static_cast<float>(b.x), static_cast<float>(b.y), static_cast<float>(b.z)),
                             ray))
      free_keys.insert(ray.begin(), ray.end());
  }

  // The standard time-of-flight veil and speckle filters: a pixel with a neighbour nearer and
  // another farther than itself by more than the jump mixes two surfaces (a flying pixel), and a
  // pixel with no neighbour within the jump is an isolated outlier; either is no reading.
  bool veiled(std::span<const float> depth, int x, int y, int w, int h) const {
    const float d = depth[static_cast<size_t>(y) * w + x];
    bool nearer = false, farther = false, alike = false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int u = x + dx, v = y + dy;
        if ((dx == 0 && dy == 0) || u < 0 || v < 0 || u >= w || v >= h) continue;
        const float e = depth[static_cast<size_t>(v) * w + u];
        if (!(e > 0)) continue;
        nearer = nearer || e < d - config.veil_jump;
        farther = farther || e > d + config.veil_jump;
        alike = alike || std::abs(e - d) <= config.veil_jump;
      }
    return (nearer && farther) || !alike;
  }

  void insert_sensor(size_t i, const SensorFrame& frame) {
    const Sensor& s = sensors[i];
    const RayGrid& rays = s.center_rays();
    const Vec3 o = s.origin_W();
    const double max_range = config.max_range > 0 ? config.max_range : s.max_ray_range();
    const auto& pad = padded[i];
    cloud.clear();
    free_keys.clear();
    free_ends.clear();
    const size_t n = std::min(frame.depth.size(), rays.size());
    const int w = s.width(), h = s.height();
    for (size_t p = 0; p < n; ++p) {
      const float d = frame.depth[p];
      if (!(d > 0) || !std::isfinite(d)) continue;  // no reading: no point, no free ray (as MoveIt's NaNs)
      if (config.veil_jump > 0 && veiled(frame.depth, static_cast<int>(p) % w, static_cast<int>(p) / w, w, h)) continue;
      const double f = rays.range_factor[p];
      const double r = d * f;
      const Vec3 dir{rays.x_W[p], rays.y_W[p], rays.z_W[p]};
      const bool own = p < pad.size() && r >= pad[p];  // the padded robot (or known object) or its shadow
      const Vec3 end = o + std::min(r, max_range) * dir;
      if (own || r > max_range || (!config.crop.empty() && !config.crop.contains(end))) {
        add_free_ray(o, end);
        continue;
      }
      cloud.push_back(static_cast<float>(end.x), static_cast<float>(end.y), static_cast<float>(end.z));
    }
    // Lazy updates, inner nodes once per cycle (updateInnerOccupancy), and one ray per end cell
    // (discretize): OctoMap's fast paths, faster than MoveIt's defaults, so the peer is timed at
    // its best.
    for (const octomap::OcTreeKey& k : free_keys) tree->updateNode(k, false, true);
    tree->insertPointCloud(cloud, octomap::point3d(static_cast<float>(o.x), static_cast<float>(o.y), static_cast<float>(o.z)),
                           max_range, true, true);
  }

  void distances() {
    result.min_distance = std::numeric_limits<double>::infinity();
    result.closest_zone = -1;
    result.collision = false;
    if (tree->size() == 0) return;
    auto map = std::make_shared<fcl::OcTreed>(std::static_pointer_cast<const octomap::OcTree>(tree));
    fcl::CollisionObjectd map_object(map, fcl::Transform3d::Identity());
    for (int z = 0; z < zones.size(); ++z) {
      const Pose& X = zones.X_WL[static_cast<size_t>(z)];
      const auto& convex = link_convex[static_cast<size_t>(zones.sources[static_cast<size_t>(z)].link)];
      if (!convex) continue;
      if (!std::isfinite(X.t.x)) {  // a configuration without a pose: unsafe, not free
        result.min_distance = 0;
        result.closest_zone = z;
        continue;
      }
      fcl::CollisionObjectd zone_object(convex, to_fcl(X));
      fcl::DistanceRequestd request;
      fcl::DistanceResultd out;
      fcl::distance(&map_object, &zone_object, request, out);
      const double d = std::max(out.min_distance, 0.0);  // FCL reports contact as a negative distance
      if (d < result.min_distance) {
        result.min_distance = d;
        result.closest_zone = z;
      }
    }
    result.collision = result.min_distance <= 0;
  }

  const Result& process(const CycleInput& in) {
    const auto t0 = Clock::now();
    const int dof = robot->dof();
    const int k = dof > 0 ? static_cast<int>(in.lookahead.size()) / dof : 0;
    configurations.resize(1 + k, dof);
    const bool q_ok = static_cast<int>(in.q_now.size()) == dof;
    if (q_ok) std::copy(in.q_now.begin(), in.q_now.end(), configurations[0].begin());
    for (int j = 0; j < k; ++j)
      std::copy(in.lookahead.begin() + j * dof, in.lookahead.begin() + (j + 1) * dof, configurations[1 + j].begin());
    zone_generator->generate(configurations, X_WB, zones, false);
    const bool posed = q_ok && robot_scene->set_configuration(in.q_now);
    for (size_t i = 0; i < sensors.size(); ++i) {
      if (posed) {
        render_known(i);
      } else {
        virtual_depth[i].pixels.assign(static_cast<size_t>(sensors[i].pixel_count()), NAN);
      }
      pad_virtual(i);
    }
    result.filter_ms = ms_since(t0);
    const auto t1 = Clock::now();
    for (size_t i = 0; i < sensors.size() && i < in.frames.size(); ++i) insert_sensor(i, in.frames[i]);
    tree->updateInnerOccupancy();
    result.insert_ms = ms_since(t1);
    const auto t2 = Clock::now();
    distances();
    result.distance_ms = ms_since(t2);
    return result;
  }

  std::vector<ConvexPolytope> world_zones;
};

PeerPipeline::PeerPipeline(Config config, const EngineConfig& engine) : impl_(std::make_unique<Impl>(config, engine)) {}
PeerPipeline::~PeerPipeline() = default;

const PeerPipeline::Result& PeerPipeline::process(const CycleInput& input) { return impl_->process(input); }

std::span<const ConvexPolytope> PeerPipeline::zones() const {
  Impl& m = *impl_;
  m.world_zones.resize(static_cast<size_t>(m.zones.size()));
  for (int z = 0; z < m.zones.size(); ++z)
    m.world_zones[static_cast<size_t>(z)] =
        m.zone_generator->inflated_hull(m.zones.sources[static_cast<size_t>(z)].link).transformed(m.zones.X_WL[static_cast<size_t>(z)]);
  return m.world_zones;
}

long PeerPipeline::occupied_leaves() const {
  long count = 0;
  const octomap::OcTree& t = *impl_->tree;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) count += t.isNodeOccupied(*it);
  return count;
}

bool PeerPipeline::occupied(const Vec3& p_W) const {
  const octomap::OcTreeNode* node =
      impl_->tree->search(static_cast<double>(p_W.x), static_cast<double>(p_W.y), static_cast<double>(p_W.z));
  return node && impl_->tree->isNodeOccupied(node);
}

const PeerPipeline::Config& PeerPipeline::config() const { return impl_->config; }

}  // namespace cellwatch
