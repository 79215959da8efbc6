cell: {clip_box: {min: [-2, -2, 0], max: [2, 2, 2.5]}}
sensors:
  - {name: cam0, resolution: [32, 24], intrinsics: {fx: 30, fy: 30, cx: 15.5, cy: 11.5}, depth: planar, range: [0.2, 6],
     pose: {position: [-2, -2, 2.4], look_at: [0, 0, 0.5], up: [0, 0, 1]},
     noise: {sigma: 0.01, sigma_per_m: 0.005, dropout: 0.01, outliers: 0.001, flying_pixels: 0.3, flying_pixel_jump: 0.2}}
  - {name: cam1, resolution: [24, 18], fov_deg: 50, depth: radial, range: [0.2, 6],
     pose: {matrix: [1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 3, 0, 0, 0, 1]}}
robot:
  model: builtin:rx130
  base: {position: [0, 0, 0], rpy: [0, 0, 0.5]}
  trajectory: [{t: 0.0, q: [0, 0, 1, 0, 1, 0]}, {t: 2.0, q: [1, 0.3, 1, 0, 1, 0]}]
  loop: true
  lookahead: {count: 4, dt: 0.1}
  safety_margin: 0.1
objects:
  - {name: table, box: {center: [1.2, 0, 0.4], size: [0.4, 0.8, 0.8], rpy: [0, 0, 0.2]}}
  - {name: ball, sphere: {center: [-1, 1, 0.3], radius: 0.1}}
  - {name: pole, cylinder: {center: [1, 1, 0.9], radius: 0.1, height: 1.8}}
  - {name: arm, capsule: {center: [-1, -1, 0.5], radius: 0.05, length: 0.3, rpy: [1, 0, 0]}}
  - name: cart
    box: {size: [0.5, 0.5, 1.0]}
    motion: [{t: 0, position: [1.5, -1.5, 0.5]}, {t: 4, position: [1.5, 1.5, 0.5]}]
  - name: worker
    person: {path: [[-1.8, 0], [-0.8, 0.2, 0]], speed: 1.2, height: 1.75, start: 0.5}
run: {frames: 10, rate_hz: 10, seed: 7}
live:
  rate_hz: 20
  joint_states: /joint_states
  reports: /cellwatch
  sensors:
    cam0: {image: /cam0/depth/image_rect_raw, camera_info: /cam0/depth/camera_info}
faults:
  - {sensor: cam0, at: 2.0, move: {position: [0.02, 0, 0], rpy: [0, 0, 0.01]}}
  - {sensor: cam1, from: 4.0, to: 4.5, drop: true}
  - {sensor: cam0, from: 5.0, to: 5.5, delay: 0.3}
  - {sensor: cam1, from: 6.0, to: 6.5, cover: true}
  - {joints: true, from: 7.0, to: 7.2, value: nan}
  - {joints: true, from: 8.0, to: 8.2, offset: [0.05, 0, 0, 0, 0, 0]}
engine:
  noise_sigmas: 3
  match_sigmas: 3
  calibration_error: 0.01
  filters: {mean: true, flying_pixels: true, speck_pixels: 4}
  segmentation: {depth_jump: 0.1, depth_jump_per_m: 0.02}
  footprint: {dilate: true, slope: 1.0}
  reduce_points: true
  hull_block: 0
  pool: 1
  invalid_pixels: occupied
  known_objects: [table]
  known_extent: 0.3
  static_link_zones: false
  swept_zones: true
  sweep_tolerance: 0.01
  integrity: {enabled: true, learn_frames: 5, blinded_fraction: 0.5, mismatch_pixels: 8,
              mismatch_fraction: 0.005, shift_gain: 6, shift_fraction: 0.002, stride: 1, reference_sigmas: 3}
  max_frame_age: 0.1
  max_clips: 20000
  voxel_size: 0.05
  merge_fragments: true
  threads: 0
  known_tolerance: 1.0e-6
  velocity: {stop_distance: 0.05, full_speed_distance: 1.5, max_scale_rate: 2.0, max_speed: 2.0,
             human_speed: 1.6, reaction_time: 0.1, stopping_time: 0.3, braking_deceleration: 2.5,
             intrusion_distance: 0.1, human_uncertainty: 0.0, robot_uncertainty: 0.02}
