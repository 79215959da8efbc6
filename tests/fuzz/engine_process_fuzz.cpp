// Engine::process fed arbitrary depth values (NaN, ±inf, negatives, denormals, huge values, zeros,
// raw float bits) and joint values (the same, for q_now and the lookahead), frames missing, of the
// wrong size or with any timestamp, and any cycle times, over up to four cycles of a fresh engine
// (so the camera integrity's learning and latching are reached). The engine must never crash,
// and every report must keep its promises (fuzz::check_report); a non-finite joint value must
// give an unsafe cycle with reason joint_state.
#include <cmath>
#include <vector>

#include "engine/scenario.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

// A small cell: the RX130 (DH, no meshes) between a radial and a planar camera, a known table.
const char kCell[] = R"(
cell: {clip_box: {min: [-1.5, -1.5, 0.05], max: [1.5, 1.5, 2.2]}}
sensors:
  - {name: cam0, resolution: [24, 18], fov_deg: [60, 45], depth: radial, range: [0.2, 6.0],
     pose: {position: [-1.8, -1.8, 2.6], look_at: [0, 0, 0.8]}, noise: {sigma: 0.005}}
  - {name: cam1, resolution: [20, 16], fov_deg: [60, 48], depth: planar, range: [0.3, 5.0],
     pose: {position: [1.8, 1.6, 2.5], look_at: [0, 0, 0.8]}, noise: {sigma: 0.005}}
robot:
  model: builtin:rx130
  trajectory: [{t: 0.0, q: [0.3, 0.2, 0.9, 0.0, 1.0, 0.0]}]
  lookahead: {count: 3, dt: 0.05}
  safety_margin: 0.3
objects:
  - {name: table, box: {center: [0.9, 0.0, 0.4], size: [0.4, 0.8, 0.8]}}
engine: {known_objects: [table], known_extent: 0.5, integrity: {learn_frames: 2}, threads: 1}
)";

struct Cell {
  cellwatch::Scenario scenario;
  std::vector<double> lower, upper;  // joint limits (finite stand-ins for continuous joints)
};

const Cell& cell() {
  static const Cell c = [] {
    using namespace cellwatch;
    Cell made{load_scenario(fuzz::write_scratch("engine_cell.yaml", kCell)), {}, {}};
    for (int i = 0; i < made.scenario.robot->model->dof(); ++i) {
      const Joint& j = made.scenario.robot->model->movable_joint(i);
      made.lower.push_back(std::isfinite(j.lower) ? j.lower : -4.0);
      made.upper.push_back(std::isfinite(j.upper) ? j.upper : 4.0);
    }
    return made;
  }();
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cellwatch;
  const Cell& c = cell();
  Scenario sc = c.scenario;
  const auto engine = make_engine(sc, "engine_cell.yaml", 1, false);
  const auto sensors = engine->sensors();
  const size_t dof = c.lower.size();
  fuzz::InputReader in(data, size);

  std::vector<std::vector<float>> depth(sensors.size());
  std::vector<SensorFrame> frames(sensors.size());
  std::vector<double> q(dof), lookahead;
  const int cycles = 1 + in.byte() % 4;
  double time = 0;
  for (int cycle = 0; cycle < cycles; ++cycle) {
    const uint8_t time_mode = in.byte();
    time = time_mode % 4 == 0 ? in.special_double(0, 100) : time + 1.0 / 15;
    for (size_t i = 0; i < sensors.size(); ++i) {
      const Sensor& s = sensors[i];
      const uint8_t mode = in.byte();
      size_t pixels = static_cast<size_t>(s.pixel_count());
      if (mode % 16 == 0) pixels = 0;                       // missing
      else if (mode % 16 == 1) pixels = in.byte() % (2 * pixels);  // any size
      depth[i].resize(pixels);
      const float lo = static_cast<float>(s.min_range()), hi = static_cast<float>(s.max_range());
      const uint8_t fill = in.byte();
      if (fill % 4 == 0) {  // every pixel its own value
        for (float& d : depth[i]) d = in.special_float(lo, hi);
      } else {  // one value (a wall), then runs of special values at chosen places
        const float wall = in.special_float(lo, hi);
        std::fill(depth[i].begin(), depth[i].end(), wall);
        for (int run = fill % 8; run > 0 && !depth[i].empty(); --run) {
          const size_t start = in.u32() % depth[i].size(), length = 1 + in.byte();
          const float v = in.special_float(lo, hi);
          for (size_t p = start; p < std::min(depth[i].size(), start + length); ++p) depth[i][p] = v;
        }
      }
      const double stamp = mode & 16 ? in.special_double(time - 0.2, time + 0.2) : time;
      frames[i] = {depth[i], stamp};
    }
    bool finite_joints = true;
    for (size_t j = 0; j < dof; ++j) {
      q[j] = in.special_double(c.lower[j], c.upper[j]);
      finite_joints = finite_joints && std::isfinite(q[j]);
    }
    lookahead.resize(dof * (in.byte() % 4));
    for (size_t j = 0; j < lookahead.size(); ++j) {
      lookahead[j] = in.special_double(c.lower[j % dof], c.upper[j % dof]);
      finite_joints = finite_joints && std::isfinite(lookahead[j]);
    }
    const CycleReport& r = engine->process({time, frames, q, lookahead});
    fuzz::check_report(r);
    if (!finite_joints && r.reason != UnsafeReason::joint_state) __builtin_trap();
  }
  return 0;
}
