camera_name: [a, {b: c}]
image_width: 0x10
? [complex, key]
: 3
