add_library(cellwatch_sensors
  calibration.cpp
  config_node.cpp
  frame_set.cpp
  image_io.cpp
  look_at.cpp
  pose_config.cpp
  shape.cpp
  raycast_scene.cpp
  sensor.cpp
)
cellwatch_defaults(cellwatch_sensors)
target_link_libraries(cellwatch_sensors PUBLIC cellwatch_kernels PRIVATE yaml-cpp embree PNG::PNG)
