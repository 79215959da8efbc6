add_library(cellwatch_sensors
  calibration.cpp
  cell_scenario.cpp
  live_topics.cpp
  cell_simulation.cpp
  config_node.cpp
  depth_picture.cpp
  fault_schedule.cpp
  frame_set.cpp
  image_io.cpp
  joint_log.cpp
  truth_log.cpp
  linear_motion.cpp
  look_at.cpp
  mesh_file.cpp
  noise_model.cpp
  person.cpp
  pose_config.cpp
  raycast_scene.cpp
  scene_object.cpp
  sensor.cpp
  shape.cpp
  simulated_world.cpp
  surveilled_space.cpp
)
cellwatch_defaults(cellwatch_sensors)
cellwatch_install_library(cellwatch_sensors sensors)
target_link_libraries(cellwatch_sensors PUBLIC cellwatch_kernels PRIVATE yaml-cpp embree PNG::PNG assimp::assimp)
