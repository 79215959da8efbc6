# Space nobody sees is not empty: a cart rolls into the space behind a cabinet that is hidden from
# every sensor, and the robot then reaches down to where it stands. A pipeline that treats unknown
# space as free (the MoveIt-style OctoMap + FCL peer, bench/peer_pipeline.h) drives into it; cellwatch
# counts the hidden space as occupied and stops. bench/peer_bench runs it beside the peer
# (README "Performance"); tests/bench/peer_pipeline_test.cpp checks both answers.
# World frame: origin in a floor corner of the cell, z up, metres.
#
# Geometry: two cameras side by side above the south fence (x = 1.4 and 2.6, 2.9 m high) look over
# a cabinet (x 1.4..2.6, y 1.0..1.4, 1.5 m high) towards the robot (base at y = 3.0). Behind the
# cabinet, for x in 1.4..2.6, both cameras' lines of sight pass over it only above
# z = 1.5 - 1.12 (y - 1.4): the cart (x 1.8..2.2, y 1.8..2.2, z 0.15..0.55) is hidden from both
# once it has rolled in (t >= 3.3 s). At t = 6 s the tool is at (2.0, 1.9, 0.69): its zone reaches
# 3 cm into the cart.

cell:
  clip_box: {min: [0.0, 0.0, 0.1], max: [4.0, 4.0, 2.7]}

sensors:
  # The paper cell's PMD-like noise; 70 degrees so that both cameras see the whole working region.
  - name: cam0
    resolution: [160, 120]
    fov_deg: 70
    depth: radial
    range: [0.2, 7.5]
    pose: {position: [1.4, 0.15, 2.9], look_at: [2.0, 2.4, 0.9]}
    noise: {sigma: 0.01, sigma_per_m: 0.005, dropout: 0.002, outliers: 0.0005, flying_pixels: true}
  - name: cam1
    resolution: [160, 120]
    fov_deg: 70
    depth: radial
    range: [0.2, 7.5]
    pose: {position: [2.6, 0.15, 2.9], look_at: [2.0, 2.4, 0.9]}
    noise: {sigma: 0.01, sigma_per_m: 0.005, dropout: 0.002, outliers: 0.0005, flying_pixels: true}

robot:
  model: builtin:rx130
  base: {position: [2.0, 3.0, 0.0]}
  # Waits raised (tool at 1.66 m over y = 2.72), reaches down over the cart's place from 4 s to
  # 6 s, holds, and rises again by 9.5 s. Radians.
  trajectory:
    - {t: 0.0, q: [-1.5708, -0.3, 0.9, 0.0, 1.0, 0.0]}
    - {t: 4.0, q: [-1.5708, -0.3, 0.9, 0.0, 1.0, 0.0]}
    - {t: 6.0, q: [-1.5708, 0.9, 0.9, 0.0, 1.34, 0.0]}
    - {t: 7.5, q: [-1.5708, 0.9, 0.9, 0.0, 1.34, 0.0]}
    - {t: 9.5, q: [-1.5708, -0.3, 0.9, 0.0, 1.0, 0.0]}
  lookahead: {count: 10, dt: 0.05}
  safety_margin: 0.15

objects:
  - {name: floor, box: {center: [2.0, 2.0, -0.05], size: [6.0, 6.0, 0.1]}}
  - {name: fence_north, box: {center: [2.0, 4.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: fence_east, box: {center: [4.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_west, box: {center: [-0.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_south, box: {center: [2.0, -0.3, 1.5], size: [5.0, 0.05, 3.0]}}
  # On feet (not modelled) 12 cm high, so that all of it lies inside S (the clip box starts at 0.1 m).
  - {name: cabinet, box: {center: [2.0, 1.2, 0.81], size: [1.2, 0.4, 1.38]}}
  # Rolls east behind the cabinet (seen by cam1 at first) and stops where the robot will reach.
  - name: cart
    box: {size: [0.4, 0.4, 0.4]}
    motion: [{t: 0, position: [0.5, 2.0, 0.35]}, {t: 4, position: [2.0, 2.0, 0.35]}]

engine:
  filters: {mean: true, flying_pixels: true, speck_pixels: 4}

run: {frames: 150, rate_hz: 15, seed: 1}
