#include "sensors/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::error_of;

DepthImage random_depth(std::mt19937_64& rng, int w, int h) {
  DepthImage d(w, h, kInvalidDepth);
  for (float& x : d.pixels)
    x = testing::uniform(rng, 0, 1) < 0.1 ? kInvalidDepth : static_cast<float>(testing::uniform(rng, 0.001, 65.0));
  return d;
}

// Depth PNG: millimetre quantisation, so every valid depth survives within 0.5 mm (plus float
// rounding); invalid stays invalid.
TEST(ImageIo, DepthPngRoundTripKeepsMillimetres) {
  auto rng = testing::test_rng();
  const std::string dir = testing::temp_dir();
  for (int i = 0; i < testing::property_cases(20); ++i) {
    const DepthImage d = random_depth(rng, 1 + i * 7 % 97, 1 + i * 13 % 61);
    const std::string path = dir + "/d.png";
    write_depth_png(path, d);
    const DepthImage r = read_depth_png(path);
    ASSERT_EQ(r.width, d.width);
    ASSERT_EQ(r.height, d.height);
    for (size_t k = 0; k < d.size(); ++k) {
      if (std::isnan(d.pixels[k])) {
        EXPECT_TRUE(std::isnan(r.pixels[k]));
        continue;
      }
      EXPECT_NEAR(r.pixels[k], d.pixels[k], 0.0005 + 1e-5);
      // Quantised to whole millimetres.
      EXPECT_NEAR(r.pixels[k] * 1000, std::round(r.pixels[k] * 1000), 1e-2);
    }
  }
}

TEST(ImageIo, DepthPngEdgeValues) {
  const std::string path = testing::temp_dir() + "/e.png";
  DepthImage d(6, 1, kInvalidDepth);
  d.pixels = {0.0f, 0.0004f, 0.0006f, 65.535f, 65.6f, -1.0f};
  write_depth_png(path, d);
  const DepthImage r = read_depth_png(path);
  EXPECT_TRUE(std::isnan(r.pixels[0]));  // 0 m cannot be stored: invalid
  EXPECT_TRUE(std::isnan(r.pixels[1]));  // rounds to 0 mm
  EXPECT_FLOAT_EQ(r.pixels[2], 0.001f);
  EXPECT_FLOAT_EQ(r.pixels[3], 65.535f);
  EXPECT_TRUE(std::isnan(r.pixels[4]));  // beyond 16 bits of millimetres: invalid (unknown)
  EXPECT_TRUE(std::isnan(r.pixels[5]));
}

TEST(ImageIo, IdPngRoundTrip) {
  const std::string path = testing::temp_dir() + "/ids.png";
  IdImage ids(4, 2, kNoId);
  ids.pixels = {-1, 0, 1, 7, 65534, 3, -1, 2};
  write_id_png(path, ids);
  IdImage r;
  read_id_png(path, r);
  EXPECT_EQ(r.pixels, ids.pixels);
}

TEST(ImageIo, NpyRoundTripIsExact) {
  auto rng = testing::test_rng();
  const std::string path = testing::temp_dir() + "/d.npy";
  const DepthImage d = random_depth(rng, 33, 17);
  write_depth_npy(path, d);
  DepthImage r;
  read_depth_npy(path, r);
  ASSERT_EQ(r.width, 33);
  ASSERT_EQ(r.height, 17);
  for (size_t k = 0; k < d.size(); ++k) {
    if (std::isnan(d.pixels[k]))
      EXPECT_TRUE(std::isnan(r.pixels[k]));
    else
      EXPECT_EQ(r.pixels[k], d.pixels[k]);
  }
  // The header is what NumPy writes: a 64-byte aligned dict.
  std::ifstream in(path, std::ios::binary);
  std::string head(128, '\0');
  in.read(head.data(), 128);
  EXPECT_NE(head.find("{'descr': '<f4', 'fortran_order': False, 'shape': (17, 33), }"), std::string::npos);
  EXPECT_EQ(head[127], '\n');  // 10-byte preamble + 62-character dict, padded to 128 bytes
}

TEST(ImageIo, ReadErrorsNameTheFile) {
  const std::string dir = testing::temp_dir();
  EXPECT_EQ(error_of([&] { read_depth_png(dir + "/none.png"); }),
            dir + "/none.png: cannot open file: No such file or directory");
  { std::ofstream(dir + "/text.png") << "hello"; }
  EXPECT_EQ(error_of([&] { read_depth_png(dir + "/text.png"); }), dir + "/text.png: not a PNG file");
  write_rgb_png(dir + "/rgb.png", 2, 2, std::vector<uint8_t>(12, 100));
  EXPECT_EQ(error_of([&] { read_depth_png(dir + "/rgb.png"); }),
            dir + "/rgb.png: expected a 16-bit greyscale PNG, got bit depth 8, colour type 2");
  // Truncated PNG: libpng's error, reported with the file.
  write_depth_png(dir + "/full.png", DepthImage(64, 64, 1.0f));
  std::string bytes;
  {
    std::ifstream in(dir + "/full.png", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir + "/cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const std::string cut = error_of([&] { read_depth_png(dir + "/cut.png"); });
  EXPECT_EQ(cut.rfind(dir + "/cut.png: libpng: ", 0), 0u) << cut;
  DepthImage sink;
  EXPECT_EQ(error_of([&] { read_depth_npy(dir + "/text.png", sink); }), dir + "/text.png: not a version 1 .npy file");
}

}  // namespace
}  // namespace cellwatch
