# The paper's prototype cell (Fischer & Henrich): a Staubli RX130 in a ~4 x 4 x 3 m workcell,
# watched by two PMD Vision 19k time-of-flight cameras (160 x 120 pixels, 40 degree aperture,
# radial depth) in two opposite upper corners. A conveyor runs behind the robot, a table with boxes
# stands in the south-east corner; a person enters, steps into the robot's working region and leaves.
# World frame: origin in a floor corner of the cell, z up, metres; the robot base at the centre.

cell:
  # Everything the engine considers lies in here. The floor band below 0.1 m is excluded: with
  # 25 mm depth noise, floor readings would otherwise scatter into the box as phantom objects.
  clip_box: {min: [0.0, 0.0, 0.1], max: [4.0, 4.0, 2.7]}

sensors:
  # PMD Vision 19k: 160 x 120, 40 degrees horizontal; square pixels give 30.5 degrees vertical.
  # Noise: the paper reports 25 mm mean depth error after calibration; sigma(d) = 10 mm + 5 mm/m
  # gives 25 mm at 3 m (the cell's typical depth), plus ToF flying pixels at silhouettes and rare
  # dropouts and outliers.
  - name: cam0
    resolution: [160, 120]
    fov_deg: [40, 30.5]
    depth: radial
    range: [0.2, 7.5]
    pose: {position: [0.15, 0.15, 2.9], look_at: [2.0, 2.2, 0.9]}
    noise: {sigma: 0.01, sigma_per_m: 0.005, dropout: 0.002, outliers: 0.0005, flying_pixels: true}
  - name: cam1
    resolution: [160, 120]
    fov_deg: [40, 30.5]
    depth: radial
    range: [0.2, 7.5]
    pose: {position: [3.85, 3.85, 2.9], look_at: [2.0, 1.8, 0.9]}
    noise: {sigma: 0.01, sigma_per_m: 0.005, dropout: 0.002, outliers: 0.0005, flying_pixels: true}

robot:
  model: builtin:rx130
  base: {position: [2.0, 2.0, 0.0], rpy: [0, 0, 0]}
  # A loop between both ends of the conveyor (behind the robot, +y): down over the west end, up
  # and over, down over the east end, back lower. Radians; the tool points down, 1.2-1.4 m high (its
  # zone stays clear of parcels riding the conveyor).
  trajectory:
    - {t: 0.0, q: [2.17, 0.25, 0.95, 0.0, 1.94, 0.0]}
    - {t: 2.5, q: [1.57, 0.10, 0.95, 0.0, 2.09, 0.0]}
    - {t: 5.0, q: [0.97, 0.25, 0.95, 0.0, 1.94, 0.0]}
    - {t: 7.5, q: [1.57, 0.25, 1.05, 0.0, 1.84, 0.0]}
    - {t: 10.0, q: [2.17, 0.25, 0.95, 0.0, 1.94, 0.0]}
  loop: true
  lookahead: {count: 10, dt: 0.05}
  # Must exceed the known margin (below) wherever the robot can be: with this noise, 0.13 m.
  safety_margin: 0.15

objects:
  # The cell's floor and fence: outside the clip box, they give every pixel a return within range.
  - {name: floor, box: {center: [2.0, 2.0, -0.05], size: [6.0, 6.0, 0.1]}}
  - {name: fence_north, box: {center: [2.0, 4.3, 1.5], size: [5.0, 0.05, 3.0]}}
  - {name: fence_east, box: {center: [4.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_west, box: {center: [-0.3, 2.0, 1.5], size: [0.05, 5.0, 3.0]}}
  - {name: fence_south, box: {center: [2.0, -0.3, 1.5], size: [5.0, 0.05, 3.0]}}
  # Table in the south-east, a top on four legs, with two boxes on it (placed so that their
  # shadows fall away from the robot in both cameras).
  - {name: table_top, box: {center: [3.1, 0.8, 0.73], size: [0.6, 0.8, 0.04]}}
  - {name: table_leg_1, cylinder: {center: [2.85, 0.45, 0.355], radius: 0.025, height: 0.71}}
  - {name: table_leg_2, cylinder: {center: [3.35, 0.45, 0.355], radius: 0.025, height: 0.71}}
  - {name: table_leg_3, cylinder: {center: [2.85, 1.15, 0.355], radius: 0.025, height: 0.71}}
  - {name: table_leg_4, cylinder: {center: [3.35, 1.15, 0.355], radius: 0.025, height: 0.71}}
  - {name: box_a, box: {center: [3.05, 0.65, 0.85], size: [0.3, 0.25, 0.2], rpy: [0, 0, 0.3]}}
  - {name: box_b, box: {center: [3.15, 1.05, 0.8], size: [0.2, 0.2, 0.1]}}
  # Conveyor behind the robot: a long low box, with a parcel riding along it.
  - {name: conveyor, box: {center: [2.0, 2.85, 0.4], size: [3.0, 0.5, 0.8]}}
  - name: parcel
    box: {size: [0.3, 0.3, 0.2]}
    motion: [{t: 0, position: [0.6, 2.85, 0.9]}, {t: 40, position: [3.4, 2.85, 0.9]}]
  # A worker enters from the east at t = 20 s, walks in front of the robot, steps up to the
  # conveyor's east end into the robot's working region, turns back and leaves to the west.
  - name: worker
    person: {path: [[4.6, 1.4], [3.1, 1.4], [3.0, 2.25], [2.4, 1.45], [-0.6, 1.4]], speed: 1.0, height: 1.78, start: 20}

# How the engine reads these sensors (README "Scenario files", engine section). The paper's best
# filters: a 3x3 mean on depth (edge-preserving: neighbours beyond the noise band do not mix) and
# speck removal in place of its 3x3 open; flying pixels resolved to their background where footprint
# dilation covers them without their reading (kernels/flying_pixel_resolution.h). Margins follow from each sensor's noise: 3 sigma (halved
# by the mean) plus, for the known volumes, another 3 sigma and 1 cm calibration error.
# The conveyor and the table are known: they, and the space they hide, are not obstacles (the
# paper's known objects besides the robot). The boxes on the table, the parcel and the worker are not.
engine:
  filters: {mean: true, flying_pixels: true, speck_pixels: 4}
  known_objects: [conveyor, table_top, table_leg_1, table_leg_2, table_leg_3, table_leg_4]

run: {frames: 1500, rate_hz: 15, seed: 1}
