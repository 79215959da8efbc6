# The cycle bench's 4-camera cell (bench/cycle_bench.cpp) at 160x120 and noise-free, with only its
# pole: from cam3 the pole stands in front of the robot's base and hides the space beside it,
# which the robot itself hides from cam0-2. No sensor sees it: a stop by a blind spot at the robot
# (cellwatch explain's test).
cell: {clip_box: {min: [0.0, 0.0, 0.1], max: [4.0, 4.0, 2.7]}}
sensors:
  - {name: cam0, resolution: [160, 120], fov_deg: 70, depth: radial, range: [0.2, 9.0], pose: {position: [0.15, 0.15, 2.9], look_at: [2.0, 2.0, 0.9]}}
  - {name: cam1, resolution: [160, 120], fov_deg: 70, depth: radial, range: [0.2, 9.0], pose: {position: [3.85, 3.85, 2.9], look_at: [2.0, 2.0, 0.9]}}
  - {name: cam2, resolution: [160, 120], fov_deg: 70, depth: radial, range: [0.2, 9.0], pose: {position: [3.85, 0.15, 2.9], look_at: [2.0, 2.0, 0.9]}}
  - {name: cam3, resolution: [160, 120], fov_deg: 70, depth: radial, range: [0.2, 9.0], pose: {position: [0.15, 3.85, 2.9], look_at: [2.0, 2.0, 0.9]}}
robot:
  model: builtin:rx130
  base: {position: [2.0, 2.0, 0.0]}
  trajectory: [{t: 0.0, q: [2.17, 0.25, 0.95, 0.0, 1.94, 0.0]}]
  safety_margin: 0.25
objects:
  - {name: floor, box: {center: [2.0, 2.0, -0.05], size: [8.0, 8.0, 0.1]}}
  - {name: fence_n, box: {center: [2.0, 4.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: fence_e, box: {center: [4.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_w, box: {center: [-0.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_s, box: {center: [2.0, -0.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: pole, cylinder: {center: [0.9, 3.0, 0.8], radius: 0.1, height: 1.6}}
run: {frames: 1, rate_hz: 15, seed: 1}
