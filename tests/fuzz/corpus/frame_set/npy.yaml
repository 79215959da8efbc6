format: cellwatch-frames-1
sensors: [cam0]
depth: npy
frames:
  - {frame: 0, time: 0.0}
  - {frame: 2, time: 0.1}
