// Seeded, deterministic depth-sensor noise for simulation. The result is a pure function of the
// noise-free image, the configuration, the seed, the sensor's name and the frame number: the same
// (seed, sensor, frame) always gives the same image, independent of thread or call order (every
// pixel draws from its own counter-based random stream).
//
// Applied in this order, all in the sensor's depth convention (radial or planar):
// 1. flying pixels: at a depth edge (a 4-neighbour's noise-free depth differs by more than
//    flying_pixel_jump) a pixel becomes, with probability flying_pixels, a mix a*d + (1-a)*d_n of its
//    own and that neighbour's depth, a uniform in (0, 1): the mixed returns of time-of-flight
//    cameras at silhouettes. Edges against pixels without a return are left alone.
// 2. Gaussian noise on every valid pixel: d += N(0, sigma + sigma_per_m * d).
// 3. outliers: with probability `outliers` any pixel (with or without a return) reads a depth
//    uniform in [min_range, max_range].
// 4. dropouts: with probability `dropout` a pixel reads invalid (NaN).
// Depths that end up <= 0 read invalid. Object ids are not changed (they stay ground truth).
#pragma once

#include <cstdint>

#include "sensors/image.h"
#include "sensors/sensor.h"

namespace cellwatch {

struct NoiseConfig {
  double sigma = 0;                // metres, constant part of the standard deviation
  double sigma_per_m = 0;          // growth of the standard deviation per metre of depth
  double dropout = 0;              // probability per pixel, [0, 1]
  double outliers = 0;             // probability per pixel, [0, 1]
  double flying_pixels = 0;        // probability per edge pixel, [0, 1] (scenario: true = 0.5)
  double flying_pixel_jump = 0.1;  // metres: depth difference that makes an edge

  bool any() const { return sigma > 0 || sigma_per_m > 0 || dropout > 0 || outliers > 0 || flying_pixels > 0; }
  // Standard deviation of the Gaussian term at depth d.
  double sigma_at(double d) const { return sigma + sigma_per_m * d; }
};

// Throws ConfigError naming the sensor for negative sigmas or probabilities outside [0, 1].
void validate(const NoiseConfig& noise, const std::string& sensor_name);

// Applies the noise to `depth` in place. `scratch` holds a copy of the noise-free image (reused:
// no allocation after warm-up). Never throws.
void apply_noise(const NoiseConfig& noise, const Sensor& sensor, uint64_t seed, int frame, DepthImage& depth,
                 DepthImage& scratch);

}  // namespace cellwatch
