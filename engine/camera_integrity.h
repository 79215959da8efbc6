// Camera integrity, per sensor and cycle: does the camera still see what its calibration says?
// Three checks, each with its own verdict (the engine maps them to reason codes):
//  - blinded: the pixels with a valid reading (above the minimum-range band) fall below
//    1 - blinded_fraction of the fewest the camera had while its reference was learned (lens
//    covered, blinded). Relative, because a camera that sees beyond its range or open sky in most
//    pixels from the start is not blinded: its no-reading rays are occupied, and `check` names it;
//    for the same reason a camera covered while the reference is learned is not told apart (its
//    rays are occupied all the same);
//  - robot mismatch: inside the known bodies' virtual silhouette (away from its edges, where the
//    virtual depth is continuous), real pixels that read farther than the virtual surface by more
//    than the known margin - nothing can be seen through a known body, so the joint state (or
//    the camera's pose) is wrong;
//  - moved: the static cell, learned from the first learn_frames frames (per pixel: the mean of
//    readings that stayed within twice the reference tolerance, known bodies excluded), is compared
//    with the frame at its own position and shifted by one pixel in each of the 8 directions (a
//    truncated cost: per pixel min(|d - ref| / tolerance, 1)). A camera that moved by about half
//    a pixel or more fits a shifted reference better than the unshifted one; objects that enter
//    or leave cost the same under every shift. Latched: it stays unsafe until the engine is made
//    anew (re-commissioning learns a new reference).
// The per-pixel work runs on every `stride`-th pixel of every `stride`-th row.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sensors/sensor.h"

namespace cellwatch {

class CameraIntegrity {
 public:
  struct Config {
    bool enabled = true;
    int learn_frames = 5;           // frames the static reference is learned from
    double blinded_fraction = 0.5;  // this share of the reference's valid pixels lost: blinded
    // Robot mismatch: at least this many interior pixels see past the known bodies, and this
    // fraction of the interior.
    int mismatch_pixels = 8;
    double mismatch_fraction = 0.005;
    // Moved: the best shifted cost is below the unshifted one by this much (pixel units, after
    // stride) and by this fraction of the pixels compared.
    double shift_gain = 6;
    double shift_fraction = 0.002;
    int stride = 1;
  };
  enum class Verdict { ok, blinded, robot_mismatch, moved };
  struct Result {
    Verdict verdict = Verdict::ok;
    int pixels = 0, of = 0;  // the pixels behind the verdict, out of how many checked
    double shift_gain = 0;   // (unshifted - best shifted cost) / pixels compared; > 0 fits a shift
  };
  // Margins in metres of range + per metre of range, as SensorStage::Config: the reference
  // tolerance (EngineConfig::integrity_tolerance: 3 sigma of the filtered noise whatever
  // noise_sigmas, which the shift thresholds were measured at), the known margin the silhouette's.
  CameraIntegrity(const Sensor& sensor, const Config& config, double tolerance, double tolerance_per_m,
                  double known_margin, double known_margin_per_m);

  // One frame with the known bodies' virtual image (NaN / kNoId where none). Never throws,
  // allocation-free. An empty virtual image means no known bodies.
  const Result& check(std::span<const float> depth, std::span<const float> virtual_depth,
                      std::span<const std::int32_t> virtual_ids);
  const Result& result() const { return result_; }  // of the last check
  bool learned() const { return learned_ >= config_.learn_frames; }
  bool moved() const { return moved_; }

 private:
  bool valid(float d) const { return d > min_range_ && d <= max_range_; }  // NaN fails
  bool near_known(std::span<const std::int32_t> ids, int u, int v) const;
  void learn(std::span<const float> depth, std::span<const std::int32_t> ids);
  void check_silhouette(std::span<const float> depth, std::span<const float> vd, std::span<const std::int32_t> ids);
  void check_shift(std::span<const float> depth, std::span<const std::int32_t> ids);

  const Sensor* sensor_;
  Config config_;
  double tol_, tol_per_m_, known_, known_per_m_;
  float min_range_, max_range_;
  int width_, height_;
  int learned_ = 0;
  int reference_valid_ = 0;  // the fewest valid pixels of a learned frame
  bool moved_ = false;
  Result result_, moved_result_;
  std::vector<float> sum_, lo_, hi_;
  std::vector<std::uint8_t> count_;
  std::vector<float> ref_;      // learned mean (+inf: not learned every frame; costs 1 as a shift target)
  std::vector<float> inv_tol_;  // 1 / tolerance where the learned readings stayed within it, else 0
};

}  // namespace cellwatch
