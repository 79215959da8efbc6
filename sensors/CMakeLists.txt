add_library(cellwatch_sensors
  config_node.cpp
  look_at.cpp
  shape.cpp
  raycast_scene.cpp
  sensor.cpp
)
cellwatch_defaults(cellwatch_sensors)
target_link_libraries(cellwatch_sensors PUBLIC cellwatch_kernels PRIVATE yaml-cpp embree)
