# The paper's Fig. 2 scene (tests/engine/data/pseudo_object.yaml) with a robot standing beyond the
# clip box's north-west corner, its 0.2 m zones clear of the pseudo-object, and box_c beside it: a stop
# by a true object (cellwatch explain's test).
cell: {clip_box: {min: [0.0, 0.0, 0.05], max: [4.0, 4.0, 1.5]}}
sensors:
  - {name: cam0, resolution: [120, 90], fov_deg: [70, 55], depth: planar, range: [0.2, 20],
     pose: {position: [2.0, -3.0, 2.5], look_at: [2.0, 2.0, 0.4]}}
  - {name: cam1, resolution: [120, 90], fov_deg: [70, 55], depth: planar, range: [0.2, 20],
     pose: {position: [7.0, 2.0, 2.5], look_at: [2.0, 2.0, 0.4]}}
objects:
  - {name: floor, box: {center: [2.0, 2.0, -0.05], size: [20.0, 20.0, 0.1]}}
  - {name: ceiling, box: {center: [2.0, 2.0, 6.0], size: [20.0, 20.0, 0.1]}}
  - {name: wall_n, box: {center: [2.0, 10.0, 3.0], size: [20.0, 0.1, 6.0]}}
  - {name: wall_s, box: {center: [2.0, -6.0, 3.0], size: [20.0, 0.1, 6.0]}}
  - {name: wall_e, box: {center: [10.0, 2.0, 3.0], size: [0.1, 20.0, 6.0]}}
  - {name: wall_w, box: {center: [-6.0, 2.0, 3.0], size: [0.1, 20.0, 6.0]}}
  - {name: box_a, box: {center: [1.4, 1.2, 0.5], size: [0.4, 0.4, 1.0]}}
  - {name: box_b, box: {center: [2.6, 2.8, 0.5], size: [0.4, 0.4, 1.0]}}
  - {name: box_c, box: {center: [0.45, 3.7, 0.4], size: [0.3, 0.3, 0.8]}}
robot:
  model: builtin:rx130
  base: {position: [0.2, 4.3, 0]}
  trajectory: [{t: 0, q: [0, 0, 0, 0, 0, 0]}]
  safety_margin: 0.2
engine: {known_extent: 0.3}
run: {frames: 1, rate_hz: 15, seed: 1}
