format: cellwatch-frames-1
sensors: [cam0, cam1]
depth: png
frames:
  - {frame: 0, time: 0.0}
  - {frame: 1, time: 0.013, sensors: [cam1]}
  - {frame: 2, time: 0.02}
  - {frame: 3, time: 0.03, sensors: [cam0]}
