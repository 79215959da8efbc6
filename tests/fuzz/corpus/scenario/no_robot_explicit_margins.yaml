cell: {clip_box: {min: [0, 0, 0], max: [3, 3, 2]}}
sensors:
  - {name: a, resolution: [16, 12], fov_deg: [40, 30], depth: planar, range: [0.2, 5], pose: {position: [0, 0, 2], look_at: [1.5, 1.5, 0]}}
objects:
  - {name: box, box: {center: [1.5, 1.5, 0.3], size: [0.3, 0.3, 0.6]}}
engine: {noise_margin: [0.03, 0.015], known_margin: [0.08, 0.03], invalid_pixels: empty, integrity: false, voxel_size: 0, known_extent: .inf}
