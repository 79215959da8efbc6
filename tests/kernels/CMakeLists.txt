cellwatch_test(cellwatch_kernels_tests
  SOURCES pose_test.cpp convex_polytope_test.cpp
  LIBS cellwatch_kernels)
