# The MoveIt-style peer (OctoMap + FCL; bench/peer_pipeline.h) beside cellwatch on identical frames,
# for its bench and its tests (tests/bench/): built whenever either is, compiled once.
add_library(cellwatch_peer STATIC peer_pipeline.cpp)
cellwatch_defaults(cellwatch_peer)
target_link_libraries(cellwatch_peer PUBLIC cellwatch_engine PRIVATE fcl octomap octomath)
if(NOT CELLWATCH_BUILD_BENCH)
  return()
endif()
cellwatch_bench(cellwatch_image_kernels_bench SOURCES image_kernels_bench.cpp LIBS cellwatch_kernels)
cellwatch_bench(cellwatch_sensors_bench SOURCES sensors_bench.cpp LIBS cellwatch_sensors)
cellwatch_bench(cellwatch_robot_bench SOURCES robot_bench.cpp LIBS cellwatch_robot)
# The geometry bench shares the tests' random shapes (one source file, no test framework needed).
cellwatch_bench(cellwatch_kernels_bench
  SOURCES kernels_bench.cpp ${PROJECT_SOURCE_DIR}/tests/kernels/random_polytopes.cpp
  LIBS cellwatch_kernels)
# The cycle bench counts allocations with the tests' counter (one counter for tests and benches).
cellwatch_bench(cellwatch_cycle_bench
  SOURCES cycle_bench.cpp ${PROJECT_SOURCE_DIR}/tests/kernels/allocation_counter.cpp
  LIBS cellwatch_engine)
cellwatch_bench(cellwatch_peer_bench SOURCES peer_bench.cpp LIBS cellwatch_peer)
target_compile_definitions(cellwatch_peer_bench PRIVATE CELLWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The soak: a million cycles with recurring faults, memory and latency per window (README "Soak").
add_executable(cellwatch_soak_bench soak_bench.cpp ${PROJECT_SOURCE_DIR}/tests/kernels/allocation_counter.cpp)
cellwatch_defaults(cellwatch_soak_bench)
target_link_libraries(cellwatch_soak_bench PRIVATE cellwatch_engine)
target_compile_definitions(cellwatch_soak_bench PRIVATE CELLWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Each GJK variant's time per pair, on the scenarios' real pairs and the kernels bench's (README
# "Geometry"); libccd's and FCL's GJKs are measured here and in the tests only, not in the product.
add_executable(cellwatch_gjk_bench gjk_bench.cpp ${PROJECT_SOURCE_DIR}/tests/kernels/random_polytopes.cpp
  ${PROJECT_SOURCE_DIR}/tests/kernels/fcl_oracle.cpp)
cellwatch_defaults(cellwatch_gjk_bench)
target_link_libraries(cellwatch_gjk_bench PRIVATE cellwatch_engine ccd fcl Eigen3::Eigen)
target_compile_definitions(cellwatch_gjk_bench PRIVATE CELLWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
