add_library(cellwatch_engine
  velocity_limit.cpp
  fusion.cpp
  work_budget.cpp
  fragment_groups.cpp
  voxel_occupancy.cpp
  camera_integrity.cpp
  collision_check.cpp
  object_attribution.cpp
  known_space.cpp
  shadow_hull_builder.cpp
  report_json.cpp
  sensor_stage.cpp
  engine.cpp
  scenario.cpp
  ground_truth.cpp
  simulated_input.cpp
  occupancy_map.cpp
)
cellwatch_defaults(cellwatch_engine)
cellwatch_install_library(cellwatch_engine engine)
target_link_libraries(cellwatch_engine PUBLIC cellwatch_robot PRIVATE TBB::tbb nlohmann_json::nlohmann_json octomap octomath)
