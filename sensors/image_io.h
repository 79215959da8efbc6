// Image files: depth as 16-bit PNG in millimetres (0 = invalid, the convention of recorded depth
// from Kinect/RealSense/ROS tools), object ids as 16-bit PNG, 8-bit RGB PNG for pictures, and depth
// as lossless float32 NumPy arrays (.npy). Read errors throw ConfigError naming the file.
//
// Depth PNG precision: depth is rounded to the nearest millimetre, so a round trip changes a valid
// depth by at most 0.5 mm. Depths that round to 0 mm (< 0.5 mm) or exceed 65.535 m cannot be
// stored and are written as 0 (invalid: unknown, the conservative reading). Reading gives NaN for 0.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sensors/image.h"

namespace cellwatch {

inline constexpr double kDepthPngMaxMetres = 65.535;

// One depth in the millimetre convention (16-bit PNG, ROS 16UC1): rounded, 0 = invalid, and back.
uint16_t depth_millimetres(float depth);
float depth_metres(uint16_t millimetres);

void write_depth_png(const std::string& path, const DepthImage& depth);
// Reads into `depth` (reusing its capacity). The file must be a 16-bit greyscale PNG.
void read_depth_png(const std::string& path, DepthImage& depth);
DepthImage read_depth_png(const std::string& path);

// Ids as 16-bit greyscale PNG storing id + 1 (0 = kNoId). Ids outside [-1, 65534] are written as
// 0xFFFF (and read back as 65534): the PNG is for inspection, not for ids that large.
void write_id_png(const std::string& path, const IdImage& ids);
void read_id_png(const std::string& path, IdImage& ids);

// 8-bit RGB, rgb.size() == 3 * width * height, row-major.
void write_rgb_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);
// Reads an 8-bit RGB PNG (what write_rgb_png writes).
void read_rgb_png(const std::string& path, int& width, int& height, std::vector<uint8_t>& rgb);

// Float32 little-endian NumPy array of shape (height, width), NaN kept: an exact round trip.
void write_depth_npy(const std::string& path, const DepthImage& depth);
void read_depth_npy(const std::string& path, DepthImage& depth);

}  // namespace cellwatch
