# A fast base rotation (3.2 rad/s, the wrist at 2.4 m/s) with lookahead samples 0.25 s apart: at
# frame 0 the robot is at yaw 1.6, the samples at 0.8 and 0.0, and a thin pole stands under the wrist's path at
# yaw 0.4, exactly between them. Zones at the samples alone miss it; swept zones must not.
cell: {clip_box: {min: [0.0, 0.0, 0.1], max: [4.0, 4.0, 2.7]}}
sensors:
  - {name: cam0, resolution: [160, 120], fov_deg: [40, 30.5], depth: radial, range: [0.2, 7.5],
     pose: {position: [0.15, 0.15, 2.9], look_at: [2.0, 2.2, 0.9]}, noise: {sigma: 0.005}}
  - {name: cam1, resolution: [160, 120], fov_deg: [40, 30.5], depth: radial, range: [0.2, 7.5],
     pose: {position: [3.85, 3.85, 2.9], look_at: [2.0, 1.8, 0.9]}, noise: {sigma: 0.005}}
  - {name: cam2, resolution: [160, 120], fov_deg: [40, 30.5], depth: radial, range: [0.2, 7.5],
     pose: {position: [3.85, 0.15, 2.9], look_at: [2.2, 2.0, 0.9]}, noise: {sigma: 0.005}}
  - {name: cam3, resolution: [160, 120], fov_deg: [40, 30.5], depth: radial, range: [0.2, 7.5],
     pose: {position: [0.15, 3.85, 2.9], look_at: [2.2, 2.0, 0.9]}, noise: {sigma: 0.005}}
robot:
  model: builtin:rx130
  base: {position: [2.0, 2.0, 0.0]}
  trajectory: [{t: 0.0, q: [1.6, 0.25, 0.95, 0.0, 1.94, 0.0]}, {t: 1.0, q: [-1.6, 0.25, 0.95, 0.0, 1.94, 0.0]}]
  lookahead: {count: 2, dt: 0.25}
  safety_margin: 0.06
objects:
  - {name: floor, box: {center: [2.0, 2.0, -0.05], size: [6.0, 6.0, 0.1]}}
  - {name: fence_n, box: {center: [2.0, 4.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: fence_e, box: {center: [4.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_w, box: {center: [-0.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_s, box: {center: [2.0, -0.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: pole, cylinder: {center: [2.6788, 2.2870, 0.8], radius: 0.03, height: 1.6}}
run: {frames: 1, rate_hz: 15, seed: 1}
