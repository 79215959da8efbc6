cellwatch_test(cellwatch_robot_tests
  SOURCES kinematics_test.cpp link_geometry_test.cpp urdf_model_test.cpp trajectory_test.cpp
          safety_zones_test.cpp robot_config_test.cpp robot_scene_test.cpp
  LIBS cellwatch_robot)
