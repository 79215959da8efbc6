// URDF loading (robot/urdf_model.h) on arbitrary text: a robot model or a ConfigError. Relative
// mesh names resolve in the scratch directory, which holds one small mesh, part.stl. A loaded
// model's link poses at a valid configuration (the limits' midpoints, else 0) must be finite.
#include <cmath>
#include <vector>

#include "robot/urdf_model.h"
#include "tests/fuzz/fuzz_support.h"

namespace {
const char kPartStl[] =
    "solid part\n"
    " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 0.1 0\n   vertex 0.1 0 0\n  endloop\n endfacet\n"
    " facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 0.1 0 0\n   vertex 0 0 0.1\n  endloop\n endfacet\n"
    " facet normal -1 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 0.1\n   vertex 0 0.1 0\n  endloop\n endfacet\n"
    " facet normal 1 1 1\n  outer loop\n   vertex 0.1 0 0\n   vertex 0 0.1 0\n   vertex 0 0 0.1\n  endloop\n endfacet\n"
    "endsolid part\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cellwatch;
  static const std::string dir = [] {
    fuzz::write_scratch("part.stl", kPartStl);
    return fuzz::scratch_dir();
  }();
  fuzz::expect_config_error([&] {
    const RobotModel model = parse_urdf(std::string(fuzz::as_text(data, size)), dir, "robot.urdf");
    std::vector<double> q(static_cast<size_t>(model.dof()));
    for (int i = 0; i < model.dof(); ++i) {
      const Joint& j = model.movable_joint(i);
      q[static_cast<size_t>(i)] = std::isfinite(j.lower) && std::isfinite(j.upper) ? 0.5 * (j.lower + j.upper) : 0.0;
    }
    for (const Pose& X : model.link_poses(q))
      if (!std::isfinite(X.t.x) || !std::isfinite(X.t.y) || !std::isfinite(X.t.z)) __builtin_trap();
  });
  return 0;
}
