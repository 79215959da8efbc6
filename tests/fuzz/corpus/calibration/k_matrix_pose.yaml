camera_name: cam1
image_width: 64
image_height: 48
K: [50, 0, 31.5, 0, 50, 23.5, 0, 0, 1]
D: []
R: [1, 0, 0, 0, 1, 0, 0, 0, 1]
depth: planar
range: [0.3, 4]
pose: {matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 2], [0, 0, 0, 1]]}
