#include "sensors/person.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "sensors/config_error.h"

namespace cellwatch {

namespace {

// Proportions of a 1.75 m person (metres); see person.h.
constexpr double kHipZ = 0.925, kHipY = 0.09;  // standing: foot bottom exactly on the floor
constexpr double kUpperLeg = 0.44, kUpperLegR = 0.075;
constexpr double kLowerLeg = 0.43, kLowerLegR = 0.055;
constexpr double kTorsoLow = 1.02, kTorsoHigh = 1.36, kTorsoR = 0.16;
constexpr double kHeadR = 0.10, kHeadLength = 0.06;
constexpr double kShoulderZ = 1.42, kShoulderY = 0.21;
constexpr double kUpperArm = 0.28, kUpperArmR = 0.05;
constexpr double kLowerArm = 0.30, kLowerArmR = 0.045;
constexpr double kStride = 1.4;
constexpr double kInfinity = 1e300;
constexpr double kLegSwing = 0.3, kArmSwing = 0.35;
constexpr double kKneeFlex = 0.3;   // rad per unit of backward swing: 0 leg forward, 0.6 leg back
constexpr double kElbowFlex = 0.3;  // rad, plus up to 0.2 at the ends of the arm swing

// Pose of a capsule whose segment runs from a to b (its axis z_P along b - a).
Pose segment_pose(const Vec3& a, const Vec3& b) {
  const Vec3 z = normalized(b - a);
  const Vec3 helper = std::fabs(z.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 x = normalized(cross(helper, z));
  return {Mat3::from_columns(x, cross(z, x), z), 0.5 * (a + b)};
}

// Unit limb direction swung by `angle` forward (towards +x) from straight down.
Vec3 swung(double angle) { return {std::sin(angle), 0, -std::cos(angle)}; }

}  // namespace

PersonModel::PersonModel(const PersonConfig& config)
    : config_(config), motion_(LinearMotion::along_path(config.path, config.speed, config.start)) {
  if (!(config.height >= 0.5 && config.height <= 2.5)) {
    std::ostringstream s;
    s << "person: height must be in [0.5, 2.5] m, got " << config.height;
    throw ConfigError(s.str());
  }
  const double k = config.height / 1.75;
  shapes_ = {Shape::capsule(kTorsoR * k, (kTorsoHigh - kTorsoLow) * k),
             Shape::capsule(kHeadR * k, kHeadLength * k),
             Shape::capsule(kUpperArmR * k, kUpperArm * k),
             Shape::capsule(kUpperArmR * k, kUpperArm * k),
             Shape::capsule(kLowerArmR * k, kLowerArm * k),
             Shape::capsule(kLowerArmR * k, kLowerArm * k),
             Shape::capsule(kUpperLegR * k, kUpperLeg * k),
             Shape::capsule(kUpperLegR * k, kUpperLeg * k),
             Shape::capsule(kLowerLegR * k, kLowerLeg * k),
             Shape::capsule(kLowerLegR * k, kLowerLeg * k)};
}

void PersonModel::part_poses(double t, std::vector<Pose>& out) const {
  const double k = config_.height / 1.75;
  const Vec3 base = motion_.position(t);
  Vec3 forward = motion_.direction(t);
  forward.z = 0;
  const double yaw = norm(forward) > 1e-9 ? std::atan2(forward.y, forward.x) : 0.0;
  const Pose X_WB{Mat3::from_rpy(0, 0, yaw), base};
  const bool walking = norm(motion_.velocity(t)) > 0;
  const double phase = 2 * std::numbers::pi * motion_.distance(t) / (kStride * k);
  const double swing = walking ? std::sin(phase) : 0.0;

  // Limb segments in the body frame, then the body lowered so that the lower foot stands on the
  // floor (the pelvis bobs while walking, as in a real gait).
  Vec3 a[kPartCount], b[kPartCount];
  a[0] = {0, 0, kTorsoLow * k};
  b[0] = {0, 0, kTorsoHigh * k};
  const double head_z = config_.height - (kHeadR + kHeadLength / 2) * k;
  a[1] = {0, 0, head_z - kHeadLength / 2 * k};
  b[1] = {0, 0, head_z + kHeadLength / 2 * k};
  double lowest = kInfinity;
  for (int side = 0; side < 2; ++side) {  // 0 left (+y), 1 right
    const double y = side == 0 ? 1.0 : -1.0;
    const double s = side == 0 ? swing : -swing;
    // Arms swing opposite to the leg on the same side; the elbow flexes forward.
    const double arm = -kArmSwing * s;
    a[2 + side] = {0, y * kShoulderY * k, kShoulderZ * k};
    b[2 + side] = a[2 + side] + kUpperArm * k * swung(arm);
    a[4 + side] = b[2 + side];
    b[4 + side] = a[4 + side] + kLowerArm * k * swung(arm + kElbowFlex + 0.2 * std::fabs(s));
    // Legs: the knee flexes (lower leg behind the thigh) as the leg swings back.
    const double leg = kLegSwing * s;
    a[6 + side] = {0, y * kHipY * k, kHipZ * k};
    b[6 + side] = a[6 + side] + kUpperLeg * k * swung(leg);
    a[8 + side] = b[6 + side];
    b[8 + side] = a[8 + side] + kLowerLeg * k * swung(leg - (walking ? kKneeFlex * (1 - s) : 0.0));
    lowest = std::min(lowest, b[8 + side].z - kLowerLegR * k);
  }
  const Vec3 drop{0, 0, -lowest};
  out.resize(kPartCount);
  for (int i = 0; i < kPartCount; ++i) out[static_cast<size_t>(i)] = X_WB * segment_pose(a[i] + drop, b[i] + drop);
}

}  // namespace cellwatch
