cellwatch_test(cellwatch_sensors_tests
  SOURCES
    config_node_test.cpp
    raycast_scene_test.cpp
    sensor_test.cpp
  LIBS cellwatch_sensors)
