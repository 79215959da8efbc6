// Frame-set indexes (sensors/frame_set.h) on arbitrary text: the input is frames.yaml of a folder
// that holds two valid calibrations (cam0, cam1) and a few images (a good PNG and .npy of cam0's
// frame 0, a wrongly sized PNG as cam1's frame 1, garbage as cam0's frame 2). Opening gives a
// frame set or a ConfigError; reading any recorded frame never throws and gives the sensor's size.
#include "sensors/calibration.h"
#include "sensors/frame_set.h"
#include "sensors/image_io.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

const char kCalibration[] =
    "camera_name: %s\nimage_width: 8\nimage_height: 6\n"
    "camera_matrix: {rows: 3, cols: 3, data: [8, 0, 3.5, 0, 8, 2.5, 0, 0, 1]}\n"
    "depth: planar\nrange: [0.2, 5.0]\npose: {position: [0, 0, 2], look_at: [0, 1, 0]}\n";

std::string make_folder() {
  using namespace cellwatch;
  for (const char* name : {"cam0", "cam1"}) {
    char text[512];
    std::snprintf(text, sizeof text, kCalibration, name);
    fuzz::write_scratch(std::string("set/") + name + ".yaml", text);
  }
  const std::string dir = fuzz::scratch_dir() + "/set";
  fuzz::write_scratch("set/cam0/.keep", "");
  fuzz::write_scratch("set/cam1/.keep", "");
  DepthImage good(8, 6, 1.5f), small(4, 3, 1.0f);
  write_depth_png(dir + "/cam0/000000.png", good);
  write_depth_npy(dir + "/cam0/000000.npy", good);
  write_depth_png(dir + "/cam1/000001.png", small);
  fuzz::write_scratch("set/cam0/000002.png", "\x89PNG\r\n\x1a\n garbage");
  fuzz::write_scratch("set/cam0/000002.npy", "\x93NUMPY\x01\x00\x10\x00{'descr': '<f4'");
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cellwatch;
  static const std::string dir = make_folder();
  const std::string index = fuzz::write_scratch("set/frames.yaml", fuzz::as_text(data, size));
  fuzz::expect_config_error([&] {
    const FrameSet set = FrameSet::open(dir);
    DepthImage depth;
    std::string message;
    const int frames = std::min(set.frame_count(), 64);  // the images repeat; the index is fuzzed
    for (int k = 0; k < frames; ++k)
      for (int i = 0; i < static_cast<int>(set.sensors().size()); ++i) {
        const FrameStatus status = set.read(k, i, depth, &message);
        const Sensor& s = set.sensors()[static_cast<size_t>(i)];
        if (depth.width != s.width() || depth.height != s.height()) __builtin_trap();
        if ((status == FrameStatus::ok) != message.empty()) __builtin_trap();
      }
  });
  return 0;
}
