// Size limits every reader of sensor images and calibrations shares.
#pragma once

#include <string>

namespace cellwatch {

// The most pixels a sensor (or a depth image read for one) may have, 4096 x 4096: beyond, the
// sensor's ray grids alone take gigabytes. Checked before anything is allocated.
inline constexpr long kMaxSensorPixels = 4096L * 4096L;

// "" when width x height is within kMaxSensorPixels, else why not (for the error messages).
inline std::string sensor_pixels_error(long width, long height) {
  if (width * height <= kMaxSensorPixels) return "";
  return std::to_string(width) + " x " + std::to_string(height) + " = " + std::to_string(width * height) +
         " pixels is more than a sensor may have (" + std::to_string(kMaxSensorPixels) + ", 4096 x 4096)";
}

}  // namespace cellwatch
