format: cellwatch-frames-1
sensors: [cam1, cam1]
frames:
  - {frame: -5, time: .nan}
