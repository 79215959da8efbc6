add_library(cellwatch_robot
  simulated_robot.cpp
  link_geometry.cpp
  robot_model.cpp
  dh_model.cpp
  urdf_model.cpp
  model_library.cpp
  trajectory.cpp
  safety_zones.cpp
  robot_config.cpp
  robot_scene.cpp
)
cellwatch_defaults(cellwatch_robot)
cellwatch_install_library(cellwatch_robot robot)
target_link_libraries(cellwatch_robot PUBLIC cellwatch_sensors cellwatch_kernels
                      PRIVATE Eigen3::Eigen urdfdom::urdfdom_model TBB::tbb)
# The source tree's data/ (robots/...): the last fallback of data_directory().
target_compile_definitions(cellwatch_robot PRIVATE CELLWATCH_DATA_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/data")
