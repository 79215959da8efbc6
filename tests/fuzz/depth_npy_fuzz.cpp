// The .npy depth reader (sensors/image_io.h) on arbitrary bytes: a depth image or a ConfigError.
#include "sensors/image_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cellwatch;
  const std::string path = fuzz::write_scratch("depth.npy", fuzz::as_text(data, size));
  fuzz::expect_config_error([&] {
    DepthImage depth;
    read_depth_npy(path, depth);
    // The data were in the file: 4 bytes per pixel after the header.
    if (depth.width < 1 || depth.height < 1 || depth.size() * 4 > size) __builtin_trap();
  });
  return 0;
}
