format: cellwatch-frames-1
sensors: [cam0, cam9]
depth: tiff
frames:
  - {frame: 1, time: 0.0, sensors: []}
  - {frame: 0, time: -1}
