# One camera 2.4 m up looking across a floor at a slant with a 3.5 m range (the cell of
# tests/tools/check_command_test.cpp): its upper corners see the floor beyond the range, pixels with
# no reading whose whole rays are occupied and cross the robot: a stop by no-reading pixels
# (cellwatch explain's test).
cell: {clip_box: {min: [0, 0, 0.1], max: [4, 4, 2.5]}}
sensors:
  - {name: cam0, resolution: [64, 48], fov_deg: 60, depth: radial, range: [0.2, 3.5],
     pose: {position: [0.2, 0.2, 2.4], look_at: [2.5, 2.5, 0.5]}}
robot:
  model: builtin:rx130
  base: {position: [2, 2, 0]}
  trajectory: [{t: 0, q: [0, 0.3, 1.2, 0, 1.0, 0]}]
  safety_margin: 0.2
objects:
  - {name: floor, box: {center: [2, 2, -0.05], size: [8, 8, 0.1]}}
run: {frames: 1, rate_hz: 10}
