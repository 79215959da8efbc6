// False-colour pictures of depth images for people: a colour map over a depth interval (Turbo,
// indigo near to dark red far; its outer 5 % are left out, they are nearly black), invalid pixels
// black, optional white outlines where the object id changes, and nearest-neighbour upscaling so
// that small sensor images are readable.
#pragma once

#include <cstdint>
#include <vector>

#include "sensors/image.h"

namespace cellwatch {

struct PictureOptions {
  double near = 0, far = 1;  // metres mapped to the two ends of the colour map (clamped beyond)
  int scale = 1;             // output pixels per image pixel (>= 1)
  bool outlines = true;      // white where a 4-neighbour has a different id (needs ids)
};

// Writes width * scale by height * scale RGB pixels (row-major) into `rgb`. `ids` may be null.
void depth_picture(const DepthImage& depth, const IdImage* ids, const PictureOptions& options,
                   std::vector<uint8_t>& rgb, int& out_width, int& out_height);

// The depth interval spanning the valid pixels from the `lo` to the `hi` quantile (e.g. 0.01 and
// 0.99); false when no pixel is valid.
bool depth_quantiles(const DepthImage& depth, double lo, double hi, double& near, double& far);

// Turbo colour map (Mikhailov 2019, polynomial fit), t in [0, 1].
void turbo(double t, uint8_t rgb[3]);

}  // namespace cellwatch
