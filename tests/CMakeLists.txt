add_library(cellwatch_test_support STATIC support/property.cpp)
cellwatch_defaults(cellwatch_test_support)
target_link_libraries(cellwatch_test_support PUBLIC GTest::gtest)
target_compile_definitions(cellwatch_test_support PRIVATE CELLWATCH_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")

foreach(dir kernels sensors robot engine tools bench fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# ctest runs the longest tests first when it has their durations (its cost data, which it keeps
# in Testing/Temporary/ after each run), so that the last of them does not run alone: a fresh
# build starts with those of a Release run (the tests of 1 s or more; README "Test").
set(cost_data ${CMAKE_BINARY_DIR}/Testing/Temporary/CTestCostData.txt)
if(NOT EXISTS ${cost_data})
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/Testing/Temporary)
  file(COPY_FILE ${CMAKE_CURRENT_SOURCE_DIR}/ctest_cost_data.txt ${cost_data})
endif()
