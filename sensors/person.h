// A simple articulated person for the paper's dynamic experiment: capsules for torso, head, upper
// and lower arms and legs (10 parts), walking along a path with a leg and arm swing.
//
// Body frame: origin on the floor below the pelvis, +x forward (walking direction), +y left, +z up.
// Proportions for a 1.75 m person, scaled with `height`: hips at 0.925 m, shoulders at 1.42 m,
// torso radius 0.16 m (a capsule from 0.86 m to 1.52 m), head a capsule reaching exactly `height`
// when standing. Gait: one stride (two steps) per 1.4 m walked (scaled); legs swing +-0.3 rad about
// the hips, arms +-0.35 rad opposite, knees and elbows flex, and the body is lowered so that the
// lower foot stays on the floor (the head bobs by up to ~4 cm); the swing stops while the person
// stands. Heading = direction of the path segment being walked.
#pragma once

#include <vector>

#include "kernels/pose.h"
#include "sensors/linear_motion.h"
#include "sensors/shape.h"

namespace cellwatch {

struct PersonConfig {
  std::vector<Vec3> path;  // floor points, world frame (z = floor height)
  double speed = 1.2;      // m/s
  double height = 1.75;    // m
  double start = 0;        // s: stands at path[0] until then
};

class PersonModel {
 public:
  // Throws ConfigError for an empty path, non-positive speed or a height outside [0.5, 2.5] m.
  explicit PersonModel(const PersonConfig& config);

  static constexpr int kPartCount = 10;
  // The capsule of part i (0 torso, 1 head, 2/3 left/right upper arm, 4/5 lower arm, 6/7 upper leg,
  // 8/9 lower leg).
  const Shape& part_shape(int i) const { return shapes_[static_cast<size_t>(i)]; }
  // World poses of the 10 capsules at time t (out resized to kPartCount).
  void part_poses(double t, std::vector<Pose>& out) const;
  const LinearMotion& motion() const { return motion_; }

 private:
  PersonConfig config_;
  LinearMotion motion_;
  std::vector<Shape> shapes_;
};

}  // namespace cellwatch
