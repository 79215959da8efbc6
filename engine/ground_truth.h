// Offline analysis against a simulation's ground truth: which fused objects hold a real object,
// which only the robot, and which nothing at all (pseudo-objects, paper Fig. 2); and true
// distances between safety zones and the real objects.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "engine/fused_object.h"
#include "kernels/convex_polytope.h"
#include "robot/robot_config.h"
#include "sensors/cell_scenario.h"
#include "sensors/shape.h"

namespace cellwatch {

// A true shape as a convex core and a radius (shape = core ⊕ ball): exact for boxes (radius 0),
// spheres (a point) and capsules (a segment); cylinders and meshes are their circumscribed
// polytope / convex hull, a superset.
struct TruePart {
  ConvexPolytope core;  // empty when the hull failed
  double radius = 0;
  Aabb bounds;
};
TruePart make_true_part(const PlacedShape& shape);

// Distance between a convex polytope and a true shape: exact (within 1e-8 m) for boxes, spheres
// and capsules; a lower bound for cylinders and meshes. 0 when they overlap; negative when the
// computation fails.
double distance_lower_bound(const ConvexPolytope& polytope, const TruePart& part);
double distance_lower_bound(const ConvexPolytope& polytope, const PlacedShape& shape);

class GroundTruth {
 public:
  enum class Kind { pseudo, object, robot };  // what a fused object holds

  // `robot` may be null; everything must outlive this object. Distances count only objects that are
  // not known (known_names) and lie wholly inside `space` (what the engine answers for).
  GroundTruth(const CellScenario& cell, const RobotConfig* robot, std::span<const KnownObject> known,
              const ConvexPolytope& space);

  // An object of the true scene with its parts placed (a recording's ground truth).
  struct TrueObject {
    std::string name;
    std::vector<PlacedShape> parts;
  };

  // The true scene at time t (the cell's objects) with the robot at q.
  void set_time(double t, std::span<const double> q);
  // The true scene given directly (known objects recognised by name) with the robot at q.
  void set_scene(std::span<const TrueObject> objects, std::span<const double> q);
  // Kind per object (an object touching a real object and the robot counts as object).
  void classify(std::span<const FusedObject> objects, std::vector<Kind>& out) const;
  // Smallest distance (lower bound, see above) from the zones to any unknown object wholly in S.
  double object_distance(std::span<const ConvexPolytope> zones) const;

 private:
  const CellScenario& cell_;
  const RobotConfig* robot_;
  std::vector<std::string> known_;
  const ConvexPolytope& space_;
  std::vector<TruePart> objects_, robot_parts_;
  std::vector<unsigned char> counts_;  // per entry of objects_: unknown and wholly inside S
  std::vector<Pose> X_WL_;
};

}  // namespace cellwatch
