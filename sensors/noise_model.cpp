#include "sensors/noise_model.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "sensors/config_error.h"

namespace cellwatch {

namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// A small counter-based stream per pixel: draw k of pixel p is splitmix(key ^ p, k).
class PixelStream {
 public:
  PixelStream(uint64_t key, uint64_t pixel) : state_(splitmix64(key ^ splitmix64(pixel))) {}
  double uniform() {  // [0, 1)
    state_ = splitmix64(state_);
    return static_cast<double>(state_ >> 11) * 0x1.0p-53;
  }
  double normal() {  // Box-Muller
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }

 private:
  uint64_t state_;
};

}  // namespace

void validate(const NoiseConfig& n, const std::string& sensor) {
  auto check = [&](double v, bool probability, const char* key) {
    const bool ok = std::isfinite(v) && v >= 0 && (!probability || v <= 1);
    if (!ok) {
      std::ostringstream s;
      s << "sensor '" << sensor << "': noise " << key << " must be " << (probability ? "in [0, 1]" : "non-negative")
        << ", got " << v;
      throw ConfigError(s.str());
    }
  };
  check(n.sigma, false, "sigma");
  check(n.sigma_per_m, false, "sigma_per_m");
  check(n.dropout, true, "dropout");
  check(n.outliers, true, "outliers");
  check(n.flying_pixels, true, "flying_pixels");
  check(n.flying_pixel_jump, false, "flying_pixel_jump");
}

void apply_noise(const NoiseConfig& n, const Sensor& sensor, uint64_t seed, int frame, DepthImage& depth,
                 DepthImage& scratch) {
  if (!n.any()) return;
  const uint64_t key = splitmix64(seed ^ splitmix64(fnv1a(sensor.name()) ^ splitmix64(static_cast<uint64_t>(frame))));
  scratch.width = depth.width;
  scratch.height = depth.height;
  scratch.pixels.assign(depth.pixels.begin(), depth.pixels.end());
  const DepthImage& clean = scratch;
  const int w = depth.width, h = depth.height;
  const double lo = sensor.min_range(), hi = sensor.max_range();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t k = clean.index(u, v);
      PixelStream rng(key, k);
      // Fixed draw order per pixel, so that enabling one effect does not reshuffle the others.
      const double r_flying = rng.uniform(), r_mix = rng.uniform(), r_gauss = rng.normal();
      const double r_outlier = rng.uniform(), r_outlier_depth = rng.uniform(), r_dropout = rng.uniform();
      double d = clean.pixels[k];
      if (!std::isnan(d) && n.flying_pixels > 0 && r_flying < n.flying_pixels) {
        // The 4-neighbour with the largest jump, if it is an edge.
        double best = n.flying_pixel_jump, other = NAN;
        const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
        for (int j = 0; j < 4; ++j) {
          const int uu = u + du[j], vv = v + dv[j];
          if (!clean.contains(uu, vv)) continue;
          const double dn = clean.at(uu, vv);
          if (!std::isnan(dn) && std::fabs(dn - d) > best) {
            best = std::fabs(dn - d);
            other = dn;
          }
        }
        if (!std::isnan(other)) d = r_mix * d + (1 - r_mix) * other;
      }
      if (!std::isnan(d)) d += n.sigma_at(d) * r_gauss;
      if (r_outlier < n.outliers) d = lo + (hi - lo) * r_outlier_depth;
      if (r_dropout < n.dropout || !(d > 0)) d = NAN;
      depth.pixels[k] = static_cast<float>(d);
    }
  }
}

}  // namespace cellwatch
