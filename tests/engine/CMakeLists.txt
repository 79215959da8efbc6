cellwatch_test(cellwatch_engine_tests
  SOURCES velocity_limit_test.cpp fusion_test.cpp collision_check_test.cpp shadow_hull_builder_test.cpp
    conservativeness_test.cpp adversarial_fusion_test.cpp voxel_occupancy_test.cpp
    fragment_groups_test.cpp known_space_test.cpp known_space_oracle_test.cpp scene_support.cpp engine_test.cpp fault_test.cpp sensor_stage_test.cpp
    object_attribution_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/kernels/allocation_counter.cpp
  LIBS cellwatch_engine TBB::tbb)
