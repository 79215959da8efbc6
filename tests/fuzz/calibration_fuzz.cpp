// Calibration YAML (sensors/calibration.h) on arbitrary text: a valid sensor or a ConfigError.
// A loaded calibration is written and read back, and must give the same sensor.
#include "sensors/calibration.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cellwatch;
  const std::string path = fuzz::write_scratch("cam.yaml", fuzz::as_text(data, size));
  fuzz::expect_config_error([&] {
    const Sensor s = load_calibration(path);
    const std::string again = fuzz::write_scratch("again.yaml", calibration_yaml(s));
    const Sensor t = load_calibration(again);
    if (t.width() != s.width() || t.height() != s.height() || t.name() != s.name() ||
        t.config().intrinsics.fx != s.config().intrinsics.fx || t.config().max_range != s.config().max_range)
      __builtin_trap();
  });
  return 0;
}
