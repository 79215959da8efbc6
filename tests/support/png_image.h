// A PNG file decoded to 8-bit RGB (libpng's simplified API), for the tests that check pictures:
// the analysis's PNGs and the viewer's screenshot. Tests using it link PNG::PNG.
#pragma once

#include <png.h>

#include <string>
#include <vector>

namespace cellwatch::testing {

struct RgbImage {
  int width = 0, height = 0;          // 0 x 0: the file does not decode completely
  std::vector<unsigned char> pixels;  // RGB, row-major
};

inline RgbImage read_png_rgb(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  RgbImage out;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return out;
  image.format = PNG_FORMAT_RGB;
  out.pixels.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr)) return {};
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  return out;
}

}  // namespace cellwatch::testing
