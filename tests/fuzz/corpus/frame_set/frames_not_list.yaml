format: cellwatch-frames-1
sensors: [cam0]
frames: {frame: 0}
