#include "engine/camera_integrity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "kernels/shift_cost.h"
#include "sensors/config_error.h"
#include "sensors/image.h"
#include "sensors/number_text.h"

namespace cellwatch {

namespace {

// A reading this close above the minimum range counts as "at minimum range" (a covered lens).
constexpr double kMinRangeBand = 1.05;
// Virtual depth steps larger than this between neighbours are a silhouette edge (mixed pixels).
constexpr float kEdgeJump = 0.05f;

}  // namespace

CameraIntegrity::CameraIntegrity(const Sensor& sensor, const Config& config, double tolerance, double tolerance_per_m,
                                 double known_margin, double known_margin_per_m)
    : sensor_(&sensor),
      config_(config),
      tol_(tolerance),
      tol_per_m_(tolerance_per_m),
      known_(known_margin),
      known_per_m_(known_margin_per_m),
      min_range_(static_cast<float>(sensor.min_range())),
      max_range_(static_cast<float>(sensor.max_range())),
      width_(sensor.width()),
      height_(sensor.height()) {
  const std::string where = "engine.integrity: ";
  if (config.learn_frames < 1 || config.learn_frames > 255)
    throw ConfigError(where + "learn_frames must be in [1, 255], got " + number_text(config.learn_frames));
  if (!(config.blinded_fraction > 0 && config.blinded_fraction <= 1))
    throw ConfigError(where + "blinded_fraction must be in (0, 1], got " + number_text(config.blinded_fraction));
  if (config.mismatch_pixels < 1 || !(config.mismatch_fraction >= 0 && config.mismatch_fraction <= 1))
    throw ConfigError(where + "mismatch_pixels must be >= 1 and mismatch_fraction in [0, 1], got " +
                      number_text(config.mismatch_pixels) + ", " + number_text(config.mismatch_fraction));
  if (!(config.shift_gain >= 0) || !(config.shift_fraction >= 0) || config.stride < 1)
    throw ConfigError(where + "shift_gain and shift_fraction must be >= 0 and stride >= 1, got " +
                      number_text(config.shift_gain) + ", " + number_text(config.shift_fraction) + ", " +
                      number_text(config.stride));
  if (!(tolerance >= 0) || !(tolerance_per_m >= 0 && tolerance_per_m < 1))
    throw ConfigError(where + "sensor " + sensor.name() + ": reference tolerance must be >= 0 (per metre in [0, 1)), got " +
                      number_text(tolerance) + " + " + number_text(tolerance_per_m) + "/m");
  const size_t n = static_cast<size_t>(sensor.pixel_count());
  sum_.assign(n, 0.0f);
  lo_.assign(n, std::numeric_limits<float>::infinity());
  hi_.assign(n, -std::numeric_limits<float>::infinity());
  count_.assign(n, 0);
  ref_.assign(n, std::numeric_limits<float>::infinity());
  inv_tol_.assign(n, 0.0f);
}

bool CameraIntegrity::near_known(std::span<const std::int32_t> ids, int u, int v) const {
  if (ids.empty()) return false;
  for (int y = std::max(0, v - 1); y <= std::min(height_ - 1, v + 1); ++y)
    for (int x = std::max(0, u - 1); x <= std::min(width_ - 1, u + 1); ++x)
      if (ids[static_cast<size_t>(y) * width_ + x] != kNoId) return true;
  return false;
}

const CameraIntegrity::Result& CameraIntegrity::check(std::span<const float> depth,
                                                      std::span<const float> virtual_depth,
                                                      std::span<const std::int32_t> virtual_ids) {
  result_ = Result{};
  if (!config_.enabled || depth.size() != sensor_->center_rays().size()) return result_;
  const float blind_below = static_cast<float>(kMinRangeBand * min_range_);
  // valid(d) && d >= blind_below; blind_below > min_range_
  const int n = static_cast<int>(depth.size());
  const int bad = n - count_in_range(depth, blind_below, max_range_);
  if (learned() && n - bad < (1 - config_.blinded_fraction) * reference_valid_) {
    result_ = {Verdict::blinded, bad, n, 0};
    return result_;
  }
  if (moved_) return result_ = moved_result_;
  const bool known = !virtual_depth.empty() && virtual_ids.size() == depth.size();
  const auto ids = known ? virtual_ids : std::span<const std::int32_t>();
  // The static reference first: a moved camera also breaks the silhouette, and it latches.
  if (learned()) check_shift(depth, ids);
  if (result_.verdict != Verdict::ok) return result_;
  const Result shift = result_;
  if (known) check_silhouette(depth, virtual_depth, ids);
  if (result_.verdict != Verdict::ok) return result_;
  result_ = shift;
  if (!learned()) {
    reference_valid_ = learned_ == 0 ? n - bad : std::min(reference_valid_, n - bad);
    learn(depth, ids);
  }
  return result_;
}

// Nothing is seen through a known body: inside its silhouette (where the virtual depth is
// continuous over the 3x3 neighbourhood) a valid reading farther than the virtual surface plus the
// known margin means the body is not where the joint state (and the calibration) put it.
void CameraIntegrity::check_silhouette(std::span<const float> depth, std::span<const float> vd,
                                       std::span<const std::int32_t> ids) {
  const auto& rf = sensor_->center_rays().range_factor;
  int interior = 0, past = 0;
  for (int v = 1; v + 1 < height_; v += config_.stride) {
    for (int u = 1; u + 1 < width_; u += config_.stride) {
      const size_t p = static_cast<size_t>(v) * width_ + u;
      if (ids[p] == kNoId) continue;
      bool continuous = true;
      for (int dv = -1; dv <= 1 && continuous; ++dv)
        for (int du = -1; du <= 1 && continuous; ++du) {
          const size_t q = static_cast<size_t>(v + dv) * width_ + (u + du);
          continuous = ids[q] != kNoId && std::fabs(vd[q] - vd[p]) <= kEdgeJump;
        }
      if (!continuous) continue;
      ++interior;
      const double margin = known_ / rf[p] + known_per_m_ * vd[p];
      past += valid(depth[p]) && depth[p] > vd[p] + margin;
    }
  }
  if (past >= config_.mismatch_pixels && past >= config_.mismatch_fraction * interior)
    result_ = {Verdict::robot_mismatch, past, interior, 0};
}

void CameraIntegrity::learn(std::span<const float> depth, std::span<const std::int32_t> ids) {
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      const size_t p = static_cast<size_t>(v) * width_ + u;
      const float d = depth[p];
      if (!valid(d) || near_known(ids, u, v)) continue;
      sum_[p] += d;
      lo_[p] = std::min(lo_[p], d);
      hi_[p] = std::max(hi_[p], d);
      ++count_[p];
    }
  if (++learned_ < config_.learn_frames) return;
  const auto& rf = sensor_->center_rays().range_factor;
  for (size_t p = 0; p < ref_.size(); ++p) {
    if (count_[p] != config_.learn_frames) continue;
    ref_[p] = sum_[p] / static_cast<float>(count_[p]);
    const double tol = tol_ / rf[p] + tol_per_m_ * ref_[p];
    const bool stable = hi_[p] - lo_[p] <= 2 * tol;
    inv_tol_[p] = stable ? static_cast<float>(tol > 0 ? 1 / tol : std::numeric_limits<float>::max()) : 0.0f;
  }
}

// The truncated cost of the frame against the reference unshifted and shifted by one pixel in each
// direction, over the stable reference pixels away from the image border and the known bodies
// (kernels/shift_cost.h: one SIMD pass).
void CameraIntegrity::check_shift(std::span<const float> depth, std::span<const std::int32_t> ids) {
  const ShiftCostInput in{{width_, height_}, depth, ref_, inv_tol_, ids, kNoId, min_range_, max_range_, config_.stride};
  ShiftCosts costs;
  shift_costs(in, costs);
  const std::array<double, 9>& cost = costs.cost;
  const int compared = costs.compared;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 9; ++k)
    if (k != 4) best = std::min(best, cost[k]);
  const double gain = cost[4] - best;
  result_.of = compared;
  result_.pixels = static_cast<int>(std::lround(std::max(gain, 0.0)));
  result_.shift_gain = compared > 0 ? gain / compared : 0;
  if (compared > 0 && gain > config_.shift_gain && gain > config_.shift_fraction * compared) {
    result_.verdict = Verdict::moved;
    moved_ = true;
    moved_result_ = result_;
  }
}

}  // namespace cellwatch
