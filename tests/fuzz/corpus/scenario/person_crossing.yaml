# The paper's dynamic experiment: the robot holds still, a person walks past in front of it.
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
  - name: walker
    person: {path: [[4.6, 1.3], [-0.6, 1.3]], speed: 1.0, height: 1.75}
engine:
  filters: {mean: true, flying_pixels: true}
run: {frames: 75, rate_hz: 15, seed: 5}
