camera_name: cam0
image_width: 160
image_height: 120
camera_matrix: {rows: 3, cols: 3, data: [220, 0, 79.5, 0, 220, 59.5, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
projection_matrix: {rows: 3, cols: 4, data: [220, 0, 79.5, 0, 0, 220, 59.5, 0, 0, 0, 1, 0]}
depth: radial
range: [0.2, 7.5]
pose: {position: [0.15, 0.15, 2.9], look_at: [2.0, 2.2, 0.9]}
