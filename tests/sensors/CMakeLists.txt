cellwatch_test(cellwatch_sensors_tests
  SOURCES
    calibration_test.cpp
    cell_scenario_test.cpp
    config_node_test.cpp
    depth_picture_test.cpp
    frame_set_test.cpp
    image_io_test.cpp
    joint_log_test.cpp
    live_topics_test.cpp
    truth_log_test.cpp
    noise_model_test.cpp
    raycast_scene_test.cpp
    scene_object_test.cpp
    sensor_test.cpp
    shape_test.cpp
    surveilled_space_test.cpp
  LIBS cellwatch_sensors)
