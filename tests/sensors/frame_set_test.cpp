#include "sensors/frame_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sensors/image_io.h"
#include "tests/sensors/sensors_test_support.h"
#include "tests/support/property.h"

namespace cellwatch {
namespace {

using testing::error_of;

TEST(FrameSet, WriteAndReadBack) {
  auto rng = testing::test_rng();
  const std::string dir = testing::temp_dir() + "/seq";
  std::vector<Sensor> sensors;
  {
    Sensor::Config a = testing::random_sensor(rng, DepthKind::radial, 16, 12).config();
    a.name = "left";
    Sensor::Config b = testing::random_sensor(rng, DepthKind::planar, 20, 10).config();
    b.name = "right";
    sensors = {Sensor(a), Sensor(b)};
  }
  std::vector<std::vector<DepthImage>> written;
  {
    FrameSetWriter w(dir, sensors);
    for (int f = 0; f < 5; ++f) {
      std::vector<DepthImage> frame;
      for (const Sensor& s : sensors) {
        DepthImage d(s.width(), s.height(), kInvalidDepth);
        for (float& x : d.pixels)
          if (testing::uniform(rng, 0, 1) > 0.2) x = static_cast<float>(testing::uniform(rng, 0.2, 7.5));
        frame.push_back(d);
      }
      w.write(2 * f, 2 * f / 15.0, frame);
      written.push_back(frame);
    }
    EXPECT_EQ(error_of([&] { w.write(8, 1.0, written[0]); }),
              dir + "/frames.yaml: frame number 8 not above the previous 8");
    EXPECT_EQ(error_of([&] { w.write(9, 1.0, std::span<const DepthImage>(written[0].data(), 1)); }),
              dir + "/frames.yaml: frame 9 has 1 images for 2 sensors");
  }
  const FrameSet fs = FrameSet::open(dir);
  ASSERT_EQ(fs.sensors().size(), 2u);
  EXPECT_EQ(fs.sensors()[1].name(), "right");
  EXPECT_EQ(fs.sensors()[1].intrinsics(), sensors[1].intrinsics());
  EXPECT_EQ(fs.sensors()[0].X_WS().t, sensors[0].X_WS().t);
  ASSERT_EQ(fs.frame_count(), 5);
  DepthImage d;
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(fs.frame_number(k), 2 * k);
    EXPECT_DOUBLE_EQ(fs.time(k), 2 * k / 15.0);
    for (int s = 0; s < 2; ++s) {
      ASSERT_EQ(fs.read(k, s, d), FrameStatus::ok);
      const DepthImage& ref = written[static_cast<size_t>(k)][static_cast<size_t>(s)];
      ASSERT_EQ(d.size(), ref.size());
      for (size_t p = 0; p < d.size(); ++p) {
        if (std::isnan(ref.pixels[p]))
          EXPECT_TRUE(std::isnan(d.pixels[p]));
        else
          EXPECT_NEAR(d.pixels[p], ref.pixels[p], 0.0005 + 1e-6);
      }
    }
  }
  // A recording is never overwritten by accident.
  EXPECT_EQ(error_of([&] { FrameSetWriter again(dir, sensors); }),
            dir + "/frames.yaml: a frame set exists already (not overwriting a recording)");
}

TEST(FrameSet, DamagedFramesGiveAStatusNotAnException) {
  auto rng = testing::test_rng();
  const std::string dir = testing::temp_dir();
  const std::vector<Sensor> sensors = {testing::random_sensor(rng, DepthKind::radial, 8, 6)};
  {
    FrameSetWriter w(dir, sensors);
    for (int f = 0; f < 3; ++f) w.write(f, f * 0.1, std::vector<DepthImage>{DepthImage(8, 6, 2.0f)});
  }
  const FrameSet fs = FrameSet::open(dir);
  std::filesystem::remove(fs.depth_path(0, 0));
  { std::ofstream(fs.depth_path(1, 0)) << "garbage"; }
  write_depth_png(fs.depth_path(2, 0), DepthImage(4, 4, 1.0f));
  DepthImage d;
  std::string why;
  EXPECT_EQ(fs.read(0, 0, d, &why), FrameStatus::missing);
  EXPECT_EQ(why, fs.depth_path(0, 0) + ": missing");
  EXPECT_EQ(d.width, 8);
  EXPECT_TRUE(std::isnan(d.pixels[0]));
  EXPECT_EQ(fs.read(1, 0, d, &why), FrameStatus::unreadable);
  EXPECT_EQ(why, fs.depth_path(1, 0) + ": not a PNG file");
  EXPECT_EQ(fs.read(2, 0, d, &why), FrameStatus::wrong_size);
  EXPECT_EQ(why, fs.depth_path(2, 0) + ": image is 4x4, sensor 'cam' is 8x6");
  EXPECT_EQ(d.width, 8);
}

TEST(FrameSet, IndexErrorsNameFileAndKey) {
  auto rng = testing::test_rng();
  const std::string dir = testing::temp_dir();
  const std::vector<Sensor> sensors = {testing::random_sensor(rng, DepthKind::radial, 8, 6)};
  { FrameSetWriter w(dir, sensors); }
  auto with_index = [&](const std::string& text) {
    std::ofstream(dir + "/frames.yaml") << text;
    return error_of([&] { FrameSet::open(dir); });
  };
  EXPECT_EQ(with_index("format: cellwatch-frames-1\nsensors: [cam]\nframes:\n"), "");
  EXPECT_EQ(with_index("format: other\nsensors: [cam]\n"),
            dir + "/frames.yaml: format: expected cellwatch-frames-1, got other");
  EXPECT_EQ(with_index("format: cellwatch-frames-1\nsensors: [nope]\n"), dir + "/nope.yaml: cannot open file");
  // Checked before the second calibration is read: a long list of one name costs one read.
  EXPECT_EQ(with_index("format: cellwatch-frames-1\nsensors: [cam, cam]\n"),
            dir + "/frames.yaml: sensors[1]: duplicate sensor name 'cam'");
  EXPECT_EQ(
      with_index(
          "format: cellwatch-frames-1\nsensors: [cam]\nframes:\n  - {frame: 3, time: 0}\n  - {frame: 2, time: 1}\n"),
      dir + "/frames.yaml: frames[1].frame: frame numbers must increase, got 2 after 3");
}

TEST(FrameSet, NpyKeepsFloatDepthExactly) {
  auto rng = testing::test_rng();
  const std::string dir = testing::temp_dir() + "/npy";
  const std::vector<Sensor> sensors = {testing::random_sensor(rng, DepthKind::planar, 12, 9)};
  std::vector<DepthImage> frames;
  {
    FrameSetWriter w(dir, sensors, false, DepthFileFormat::npy);
    for (int f = 0; f < 3; ++f) {
      DepthImage d(12, 9, kInvalidDepth);
      for (float& x : d.pixels)
        if (testing::uniform(rng, 0, 1) > 0.2) x = static_cast<float>(testing::uniform(rng, 1e-4, 70.0));
      w.write(f, f * 0.05, std::vector<DepthImage>{d});
      frames.push_back(d);
    }
  }
  const FrameSet fs = FrameSet::open(dir);
  EXPECT_EQ(fs.depth_format(), DepthFileFormat::npy);
  EXPECT_EQ(fs.depth_path(2, 0), dir + "/" + sensors[0].name() + "/000002.npy");
  DepthImage d;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(fs.read(k, 0, d), FrameStatus::ok);
    for (size_t p = 0; p < d.size(); ++p) {
      const float ref = frames[static_cast<size_t>(k)].pixels[p];
      if (std::isnan(ref))
        EXPECT_TRUE(std::isnan(d.pixels[p]));
      else
        EXPECT_EQ(d.pixels[p], ref);  // bit for bit, beyond what a PNG could store (above 65.535 m too)
    }
  }
  // A truncated or lying header is unreadable, never an allocation of its claimed size.
  {
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (100000, 100000), }";
    while ((10 + header.size() + 1) % 64 != 0) header += ' ';
    header += '\n';
    std::string bytes = "\x93NUMPY";
    bytes += {'\x01', '\x00', static_cast<char>(header.size()), '\x00'};
    std::ofstream(fs.depth_path(1, 0), std::ios::binary | std::ios::trunc) << bytes << header << "0123";
  }
  std::string why;
  EXPECT_EQ(fs.read(1, 0, d, &why), FrameStatus::unreadable);
  EXPECT_EQ(why, fs.depth_path(1, 0) + ": truncated .npy data");
}

TEST(FrameSet, FramesMayHoldASubsetOfTheSensors) {
  auto rng = testing::test_rng();
  const std::string dir = testing::temp_dir();
  Sensor::Config a = testing::random_sensor(rng, DepthKind::radial, 8, 6).config();
  a.name = "a";
  Sensor::Config b = a;
  b.name = "b";
  const std::vector<Sensor> sensors = {Sensor(a), Sensor(b)};
  { FrameSetWriter w(dir, sensors); }
  write_depth_png(dir + "/a/000000.png", DepthImage(8, 6, 1.0f));
  write_depth_png(dir + "/b/000001.png", DepthImage(8, 6, 2.0f));
  std::ofstream(dir + "/frames.yaml") << "format: cellwatch-frames-1\nsensors: [a, b]\nframes:\n"
                                         "  - {frame: 0, time: 0.0, sensors: [a]}\n"
                                         "  - {frame: 1, time: 0.01, sensors: [b]}\n";
  const FrameSet fs = FrameSet::open(dir);
  EXPECT_EQ(fs.depth_format(), DepthFileFormat::png);
  EXPECT_EQ(fs.sensor_index("b"), 1);
  EXPECT_EQ(fs.sensor_index("c"), -1);
  EXPECT_TRUE(fs.holds(0, 0));
  EXPECT_FALSE(fs.holds(0, 1));
  EXPECT_FALSE(fs.holds(1, 0));
  EXPECT_TRUE(fs.holds(1, 1));
  DepthImage d;
  std::string why;
  EXPECT_EQ(fs.read(1, 1, d, &why), FrameStatus::ok);
  EXPECT_FLOAT_EQ(d.pixels[0], 2.0f);
  EXPECT_EQ(fs.read(1, 0, d, &why), FrameStatus::missing);
  EXPECT_EQ(why, fs.depth_path(1, 0) + ": not in this frame (frames.yaml lists a subset)");
  std::ofstream(dir + "/frames.yaml") << "format: cellwatch-frames-1\nsensors: [a, b]\nframes:\n"
                                         "  - {frame: 0, time: 0.0, sensors: [c]}\n";
  EXPECT_EQ(error_of([&] { FrameSet::open(dir); }),
            dir + "/frames.yaml: frames[0].sensors[0]: no sensor named 'c' in sensors");
  std::ofstream(dir + "/frames.yaml") << "format: cellwatch-frames-1\nsensors: [a, b]\ndepth: tiff\n";
  EXPECT_EQ(error_of([&] { FrameSet::open(dir); }), dir + "/frames.yaml: depth: expected png or npy, got tiff");
}

}  // namespace
}  // namespace cellwatch
