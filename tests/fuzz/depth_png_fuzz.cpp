// The depth PNG reader (sensors/image_io.h) on arbitrary bytes: a depth image or a ConfigError.
#include "sensors/image_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cellwatch;
  const std::string path = fuzz::write_scratch("depth.png", fuzz::as_text(data, size));
  fuzz::expect_config_error([&] {
    DepthImage depth;
    read_depth_png(path, depth);
    // What was read is a valid image: a size and one finite positive depth or NaN per pixel.
    if (depth.width < 1 || depth.height < 1 || depth.size() != static_cast<size_t>(depth.width) * depth.height)
      __builtin_trap();
    for (const float d : depth.pixels)
      if (!(d > 0 && d <= kDepthPngMaxMetres) && d == d) __builtin_trap();
  });
  return 0;
}
