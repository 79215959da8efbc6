// Random noise-free cells for the engine's ground-truth tests: a clip box, 1..8 sensors around and
// above it looking in, and random boxes, spheres and capsules inside, rendered exactly.
#pragma once

#include <memory>
#include <random>
#include <span>
#include <vector>

#include "engine/engine.h"

#include "kernels/aabb.h"
#include "kernels/pose.h"
#include "sensors/image.h"
#include "sensors/sensor.h"
#include "sensors/shape.h"

namespace cellwatch::testing {

// The width (in sensor footprints) below which an object may go undetected: the conservativeness
// suites skip smaller ones (conservativeness_test.cpp's kDetectionCapability).
inline constexpr double kDetectionCapability = 3.0;

struct TrueObject {
  Shape shape;
  Pose X_WO;
};

struct RandomCell {
  Aabb clip_box;
  std::vector<Sensor> sensors;
  std::vector<TrueObject> objects;
  std::vector<DepthImage> depth;  // per sensor, exact
};

struct RandomCellOptions {
  int min_sensors = 1, max_sensors = 8;
  int min_objects = 1, max_objects = 6;
  int min_width = 96, max_width = 160;  // pixels; height follows the aspect 4:3
  int pixel_multiple = 1;                // width and height rounded down to a multiple (pooling)
};

RandomCell random_cell(std::mt19937_64& rng, const RandomCellOptions& options = {});

// Renders (or re-renders) every sensor's exact depth of the objects.
void render(RandomCell& cell);

// The object's smallest width (box: shortest edge; sphere, capsule: diameter) in pixel footprints
// of the sensor that sees it coarsest (footprint = depth of its centre / focal length). Below
// about 3 an object can slip between the pixel-centre rays of a sensor: the detection capability.
double width_in_footprints(const RandomCell& cell, const TrueObject& object);
double width_in_footprints(std::span<const Sensor> sensors, const TrueObject& object);

// Exact Euclidean distance between a convex polytope and a true object (0 when they overlap).
double true_distance(const ConvexPolytope& zone, const TrueObject& object);

// A robot (at a random configuration, base at the origin) in a room whose floor lies far below
// and whose walls close it, 2 to 4 cameras around it, optional unknown objects near it (not
// touching the robot), rendered exactly. The engine's configuration is noise-free with small
// margins; callers may change it before building the engine.
struct RobotCell {
  EngineConfig config;
  std::vector<double> q;
  std::vector<TrueObject> objects;
  std::vector<DepthImage> depth;  // per sensor
};
RobotCell random_robot_cell(std::mt19937_64& rng, std::shared_ptr<const RobotModel> model, int objects);

// Gaussian depth noise (sigma + sigma_per_m x depth) on every image of the cell, and its margins
// as the scenario loader derives them without the mean filter: the noise margin noise_sigmas
// sigma, the known margin that plus 3 sigma and 1 cm calibration error (README "What is
// guaranteed"), with the safety margin raised above the known margin where needed. The noise is
// seeded per cell by `seed`.
void add_noise(std::vector<DepthImage>& depth, std::span<const Sensor> sensors, double sigma, double sigma_per_m,
               std::uint64_t seed);
void add_noise(RobotCell& cell, double sigma, double sigma_per_m, double noise_sigmas, std::uint64_t seed);

// One-sided tail of the standard normal beyond k sigma: the chance that one reading errs farther
// than a k-sigma margin (the statistical bound of the noise margins).
double normal_tail(double k);

// A random point inside p: a convex combination of its vertices with weights w^power, w uniform in
// [0, 1] (a higher power puts more points near the vertices, edges and faces).
Vec3 random_point_in(std::mt19937_64& rng, const ConvexPolytope& p, int power = 1);

}  // namespace cellwatch::testing
