#include "tests/engine/scene_support.h"

#include <algorithm>
#include <cmath>

#include "engine/ground_truth.h"
#include "robot/robot_model.h"
#include "robot/robot_scene.h"
#include "sensors/look_at.h"
#include "sensors/noise_model.h"
#include "sensors/raycast_scene.h"

namespace cellwatch::testing {

RandomCell random_cell(std::mt19937_64& rng, const RandomCellOptions& o) {
  std::uniform_real_distribution<double> u(0, 1);
  RandomCell cell;
  const Vec3 size{2 + 3 * u(rng), 2 + 3 * u(rng), 1.5 + 1.5 * u(rng)};
  cell.clip_box = Aabb::from_min_max({-size.x / 2, -size.y / 2, 0}, {size.x / 2, size.y / 2, size.z});
  const int n = std::uniform_int_distribution<int>(o.min_sensors, o.max_sensors)(rng);
  const double phase = 6.283 * u(rng);
  for (int i = 0; i < n; ++i) {
    Sensor::Config c;
    c.name = "cam" + std::to_string(i);
    c.width = std::uniform_int_distribution<int>(o.min_width, o.max_width)(rng);
    c.height = std::max(3, c.width * 3 / 4);
    c.width -= c.width % o.pixel_multiple;
    c.height -= c.height % o.pixel_multiple;
    // Wide enough to see most of the box from where it stands.
    c.intrinsics = Intrinsics::from_fov(c.width, c.height, 60 + 30 * u(rng), 45 + 25 * u(rng));
    c.depth_kind = u(rng) < 0.5 ? DepthKind::radial : DepthKind::planar;
    c.min_range = 0.1;
    c.max_range = 40;
    const double az = phase + 6.283 * (i + 0.3 * u(rng)) / n;
    const double r = 0.6 * std::max(size.x, size.y) + 1.0 + u(rng);
    const Vec3 pos{r * std::cos(az), r * std::sin(az), size.z + 0.3 + 1.5 * u(rng)};
    const Vec3 target = cell.clip_box.center() + Vec3{u(rng) - 0.5, u(rng) - 0.5, -0.3 * u(rng)};
    c.X_WS = look_at(pos, target);
    cell.sensors.emplace_back(c);
  }
  const int m = std::uniform_int_distribution<int>(o.min_objects, o.max_objects)(rng);
  for (int k = 0; k < m; ++k) {
    const double kind = u(rng);
    Shape s = kind < 0.4   ? Shape::box({0.1 + 0.6 * u(rng), 0.1 + 0.6 * u(rng), 0.1 + 1.2 * u(rng)})
              : kind < 0.7 ? Shape::sphere(0.05 + 0.3 * u(rng))
                           : Shape::capsule(0.05 + 0.2 * u(rng), 0.1 + 0.8 * u(rng));
    const Vec3 c{(u(rng) - 0.5) * size.x * 0.8, (u(rng) - 0.5) * size.y * 0.8, 0.1 + u(rng) * size.z * 0.8};
    cell.objects.push_back({s, Pose::from_rpy(c, {6.283 * u(rng), 6.283 * u(rng), 6.283 * u(rng)})});
  }
  render(cell);
  return cell;
}

void render(RandomCell& cell) {
  RaycastScene scene;
  // The room: floor just below the clip box, walls and ceiling far outside, so that every ray
  // returns a depth (a ray without a return would be unknown, hence occupied).
  const Vec3 c = cell.clip_box.center();
  const struct {
    Vec3 center, size;
  } room[] = {{{c.x, c.y, -0.07}, {30, 30, 0.1}}, {{c.x, c.y, 12}, {30, 30, 0.1}},
              {{c.x - 15, c.y, 5}, {0.1, 30, 20}}, {{c.x + 15, c.y, 5}, {0.1, 30, 20}},
              {{c.x, c.y - 15, 5}, {30, 0.1, 20}}, {{c.x, c.y + 15, 5}, {30, 0.1, 20}}};
  for (const auto& wall : room) scene.set_pose(scene.add_box(wall.size, 1000), Pose::translation(wall.center));
  for (size_t k = 0; k < cell.objects.size(); ++k) {
    const int part = cell.objects[k].shape.add_to(scene, static_cast<int>(k));
    scene.set_pose(part, cell.objects[k].X_WO);
  }
  scene.commit();
  cell.depth.resize(cell.sensors.size());
  IdImage ids;
  for (size_t i = 0; i < cell.sensors.size(); ++i) scene.render(cell.sensors[i], cell.depth[i], ids);
}

double width_in_footprints(const RandomCell& cell, const TrueObject& o) { return width_in_footprints(cell.sensors, o); }

double width_in_footprints(std::span<const Sensor> sensors, const TrueObject& o) {
  const Shape& s = o.shape;
  const double width = s.type == ShapeType::box ? std::min({s.size.x, s.size.y, s.size.z}) : 2 * s.radius;
  double worst = INFINITY;
  for (const Sensor& sensor : sensors) {
    double u, v, depth;
    if (!sensor.project(o.X_WO.t, u, v, depth)) continue;
    const double footprint = depth / std::min(sensor.intrinsics().fx, sensor.intrinsics().fy);
    worst = std::min(worst, width / footprint);
  }
  return worst;
}

double true_distance(const ConvexPolytope& zone, const TrueObject& o) {
  return distance_lower_bound(zone, PlacedShape{o.shape, o.X_WO});
}

RobotCell random_robot_cell(std::mt19937_64& rng, std::shared_ptr<const RobotModel> model, int objects) {
  std::uniform_real_distribution<double> u(0, 1);
  RobotCell cell;
  EngineConfig& c = cell.config;
  c.clip_box = Aabb::from_min_max({-1.8, -1.8, 0.05}, {1.8, 1.8, 2.4});
  const int n = 2 + static_cast<int>(u(rng) * 3);
  for (int i = 0; i < n; ++i) {
    Sensor::Config s;
    s.name = "cam" + std::to_string(i);
    s.width = 128;
    s.height = 96;
    s.intrinsics = Intrinsics::from_fov(128, 96, 75, 60);
    s.depth_kind = i % 2 ? DepthKind::planar : DepthKind::radial;
    s.min_range = 0.2;
    s.max_range = 40;
    const double az = 6.283 * (i + 0.3 * u(rng)) / n;
    s.X_WS = look_at({3.6 * std::cos(az), 3.6 * std::sin(az), 2.8 + 0.4 * u(rng)}, {0, 0, 0.9});
    c.sensors.push_back(s);
  }
  SensorStage::Config stage;
  stage.noise_margin = 0.01f;
  stage.known_margin = 0.03f;
  c.sensor_stages = {stage};
  c.robot = model;
  c.safety_margin = 0.1;
  c.known_extent = 0.3;

  cell.q.resize(model->dof());
  for (int j = 0; j < model->dof(); ++j) {
    const Joint& joint = model->movable_joint(j);
    const double lo = std::max(joint.lower, -3.0), hi = std::min(joint.upper, 3.0);
    cell.q[j] = lo + u(rng) * (hi - lo);
  }
  // Unknown objects near the robot: centred within 0.6 m of a random link, not touching any.
  const std::vector<Pose> X_WL = model->link_poses(cell.q);
  std::vector<ConvexPolytope> links;
  for (const int l : model->geometry_links()) {
    links.push_back(model->link(l).hull);
    links.back().transform(X_WL[l]);
  }
  for (int k = 0, tries = 0; k < objects && tries < 100 * objects; ++tries) {
    const double kind = u(rng);
    Shape shape = kind < 0.4   ? Shape::box({0.1 + 0.4 * u(rng), 0.1 + 0.4 * u(rng), 0.1 + 0.6 * u(rng)})
                  : kind < 0.7 ? Shape::sphere(0.05 + 0.2 * u(rng))
                               : Shape::capsule(0.05 + 0.15 * u(rng), 0.1 + 0.5 * u(rng));
    const Aabb near = links[static_cast<size_t>(u(rng) * links.size()) % links.size()].bounds().inflated(0.6);
    const Vec3 centre{near.min.x + u(rng) * (near.max.x - near.min.x), near.min.y + u(rng) * (near.max.y - near.min.y),
                      near.min.z + u(rng) * (near.max.z - near.min.z)};
    const TrueObject o{shape, Pose::from_rpy(centre, {6.283 * u(rng), 6.283 * u(rng), 6.283 * u(rng)})};
    if (!c.clip_box.contains(centre)) continue;
    bool clear = true;
    for (const ConvexPolytope& link : links) clear = clear && true_distance(link, o) > 0.02;
    if (!clear) continue;
    cell.objects.push_back(o);
    ++k;
  }

  RaycastScene scene;
  RobotParts parts(*model, scene, 0);
  const struct {
    Vec3 centre, size;
  } room[] = {{{0, 0, -4}, {24, 24, 0.1}}, {{0, 0, 8}, {24, 24, 0.1}},  {{-12, 0, 2}, {0.1, 24, 12}},
              {{12, 0, 2}, {0.1, 24, 12}}, {{0, -12, 2}, {24, 0.1, 12}}, {{0, 12, 2}, {24, 0.1, 12}}};
  for (const auto& wall : room) scene.set_pose(scene.add_box(wall.size, 1000), Pose::translation(wall.centre));
  for (size_t k = 0; k < cell.objects.size(); ++k)
    scene.set_pose(cell.objects[k].shape.add_to(scene, 2000 + static_cast<int>(k)), cell.objects[k].X_WO);
  parts.set_configuration(scene, cell.q, Pose::identity());
  scene.commit();
  cell.depth.resize(n);
  IdImage ids;
  for (int i = 0; i < n; ++i) scene.render(Sensor(c.sensors[i]), cell.depth[i], ids);
  return cell;
}

void add_noise(std::vector<DepthImage>& depth, std::span<const Sensor> sensors, double sigma, double sigma_per_m,
               std::uint64_t seed) {
  NoiseConfig noise;
  noise.sigma = sigma;
  noise.sigma_per_m = sigma_per_m;
  DepthImage scratch;
  for (size_t i = 0; i < depth.size(); ++i) apply_noise(noise, sensors[i], seed, 0, depth[i], scratch);
}

void add_noise(RobotCell& cell, double sigma, double sigma_per_m, double noise_sigmas, std::uint64_t seed) {
  std::vector<Sensor> sensors;
  for (const Sensor::Config& c : cell.config.sensors) sensors.emplace_back(c);
  add_noise(cell.depth, sensors, sigma, sigma_per_m, seed);
  for (SensorStage::Config& s : cell.config.sensor_stages) {
    s.noise_margin = static_cast<float>(noise_sigmas * sigma);
    s.noise_margin_per_m = static_cast<float>(noise_sigmas * sigma_per_m);
    s.known_margin = static_cast<float>(s.noise_margin + 3 * sigma + 0.01);
    s.known_margin_per_m = static_cast<float>(s.noise_margin_per_m + 3 * sigma_per_m);
    // The zones must reach beyond what the known volumes may hide (checked at load), wherever the
    // robot can be: at most 8 m from these cameras.
    cell.config.safety_margin = std::max(cell.config.safety_margin, s.known_margin + 8.0 * s.known_margin_per_m + 0.01);
  }
}

double normal_tail(double k) { return 0.5 * std::erfc(k / std::sqrt(2.0)); }

Vec3 random_point_in(std::mt19937_64& rng, const ConvexPolytope& p, int power) {
  std::uniform_real_distribution<double> w(0, 1);
  Vec3 sum{};
  double total = 0;
  for (const Vec3& v : p.vertices()) {
    const double x = std::pow(w(rng), power);
    sum = sum + x * v;
    total += x;
  }
  return (1 / total) * sum;
}

}  // namespace cellwatch::testing
