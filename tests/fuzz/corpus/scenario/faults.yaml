# Faults injected into the static experiment (static_boxes.yaml), one at a time after the 5 frames
# the camera integrity learns the static cell from (frame k is at k / 15 s). tests/engine/fault_test.cpp.
cell: {clip_box: {min: [0.0, 0.0, 0.1], max: [4.0, 4.0, 2.7]}}
sensors:
  - {name: cam0, resolution: [160, 120], fov_deg: [40, 30.5], depth: radial, range: [0.2, 7.5],
     pose: {position: [0.15, 0.15, 2.9], look_at: [2.0, 2.2, 0.9]},
     noise: {sigma: 0.01, sigma_per_m: 0.005}}
  - {name: cam1, resolution: [160, 120], fov_deg: [40, 30.5], depth: radial, range: [0.2, 7.5],
     pose: {position: [3.85, 3.85, 2.9], look_at: [2.0, 1.8, 0.9]},
     noise: {sigma: 0.01, sigma_per_m: 0.005}}
robot:
  model: builtin:rx130
  base: {position: [2.0, 2.0, 0.0]}
  trajectory: [{t: 0.0, q: [1.57, 0.25, 0.95, 0.0, 1.94, 0.0]}]
  safety_margin: 0.2
objects:
  - {name: floor, box: {center: [2.0, 2.0, -0.05], size: [6.0, 6.0, 0.1]}}
  - {name: fence_n, box: {center: [2.0, 4.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: fence_e, box: {center: [4.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_w, box: {center: [-0.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_s, box: {center: [2.0, -0.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: box_1, box: {center: [1.0, 1.2, 0.4], size: [0.4, 0.4, 0.8]}}
  - {name: box_2, box: {center: [3.1, 1.1, 0.3], size: [0.5, 0.3, 0.6]}}
  - {name: box_3, box: {center: [2.9, 3.0, 0.25], size: [0.3, 0.3, 0.5]}}
engine:
  filters: {mean: true, flying_pixels: true}
run: {frames: 23, rate_hz: 15, seed: 3}
faults:
  - {sensor: cam1, from: 0.32, to: 0.45, cover: true}    # frames 5, 6
  - {sensor: cam1, from: 0.59, to: 0.62, drop: true}     # frame 9
  - {sensor: cam0, from: 0.79, to: 0.82, delay: 0.3}     # frame 12
  - {joints: true, from: 0.99, to: 1.02, value: nan}     # frame 15
  - {joints: true, from: 1.19, to: 1.22, offset: [0.05, 0, 0, 0, 0, 0]}  # frame 18
  - {sensor: cam0, from: 1.39, to: 1.42, move: {position: [0.02, 0, 0], rpy: [0, 0, 0.01]}}  # frame 21
