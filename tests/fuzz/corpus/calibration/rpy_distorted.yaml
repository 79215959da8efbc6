camera_name: cam2
image_width: 8
image_height: 6
k: [8, 0, 3.5, 0, 8, 2.5, 0, 0, 1]
d: [0.1, 0, 0, 0, 0]
depth: radial
range: [0.2, 5]
pose: {position: [1, 2, 3], rpy: [3.1, 0.1, -1]}
