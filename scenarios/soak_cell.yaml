# The soak bench's cell (bench/soak_bench.cpp, README "Soak"): the paper cell made small so that a
# million cycles fit in an afternoon on one core (about 8.7 ms per cycle, 2.4 hours) — two 80 x 60 cameras in the paper's
# corners, the RX130 on a 10 s loop, a parcel and a worker passing, and a 10 s schedule of faults
# that repeats for the whole soak (the bench replays these 150 frames, faults included, over and over).
cell:
  clip_box: {min: [0.0, 0.0, 0.1], max: [4.0, 4.0, 2.7]}

sensors:
  - name: cam0
    resolution: [80, 60]
    fov_deg: [40, 30.5]
    depth: radial
    range: [0.2, 7.5]
    pose: {position: [0.15, 0.15, 2.9], look_at: [2.0, 2.2, 0.9]}
    noise: {sigma: 0.01, sigma_per_m: 0.005, dropout: 0.002, outliers: 0.0005, flying_pixels: true}
  - name: cam1
    resolution: [80, 60]
    fov_deg: [40, 30.5]
    depth: radial
    range: [0.2, 7.5]
    pose: {position: [3.85, 3.85, 2.9], look_at: [2.0, 1.8, 0.9]}
    noise: {sigma: 0.01, sigma_per_m: 0.005, dropout: 0.002, outliers: 0.0005, flying_pixels: true}

robot:
  model: builtin:rx130
  base: {position: [2.0, 2.0, 0.0], rpy: [0, 0, 0]}
  trajectory:
    - {t: 0.0, q: [2.17, 0.25, 0.95, 0.0, 1.94, 0.0]}
    - {t: 2.5, q: [1.57, 0.10, 0.95, 0.0, 2.09, 0.0]}
    - {t: 5.0, q: [0.97, 0.25, 0.95, 0.0, 1.94, 0.0]}
    - {t: 7.5, q: [1.57, 0.25, 1.05, 0.0, 1.84, 0.0]}
    - {t: 10.0, q: [2.17, 0.25, 0.95, 0.0, 1.94, 0.0]}
  loop: true
  lookahead: {count: 5, dt: 0.1}
  safety_margin: 0.15

objects:
  - {name: floor, box: {center: [2.0, 2.0, -0.05], size: [6.0, 6.0, 0.1]}}
  - {name: fence_north, box: {center: [2.0, 4.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: fence_east, box: {center: [4.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_west, box: {center: [-0.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_south, box: {center: [2.0, -0.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: conveyor, box: {center: [2.0, 2.85, 0.4], size: [3.0, 0.5, 0.8]}}
  - name: parcel
    box: {size: [0.3, 0.3, 0.2]}
    motion: [{t: 0, position: [0.6, 2.85, 0.9]}, {t: 10, position: [3.4, 2.85, 0.9]}]
  - name: worker
    person: {path: [[4.6, 1.4], [3.1, 1.4], [3.0, 2.25]], speed: 1.0, height: 1.78, start: 5}

engine:
  filters: {mean: true, flying_pixels: true, speck_pixels: 4}
  known_objects: [conveyor]

# Faults after the first second (camera integrity learns its reference from the first frames).
# No camera move: it latches until re-commissioning, by design.
faults:
  - {sensor: cam1, from: 2.0, to: 2.4, drop: true}
  - {sensor: cam0, from: 3.0, to: 3.4, delay: 0.3}
  - {sensor: cam1, from: 4.0, to: 4.6, cover: true}
  - {joints: true, from: 6.0, to: 6.2, value: nan}
  - {joints: true, from: 7.0, to: 7.3, offset: [0.15, 0, 0, 0, 0, 0]}

run: {frames: 150, rate_hz: 15, seed: 1}
