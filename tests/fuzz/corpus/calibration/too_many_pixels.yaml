camera_name: big
image_width: 16384
image_height: 16384
K: [8000, 0, 8191.5, 0, 8000, 8191.5, 0, 0, 1]
depth: planar
range: [0.2, 5]
pose: {position: [0, 0, 3]}
