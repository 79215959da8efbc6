cellwatch_test(cellwatch_kernels_tests
  SOURCES pose_test.cpp convex_polytope_test.cpp
  LIBS cellwatch_kernels)
cellwatch_test(cellwatch_image_kernels_tests
  SOURCES image_kernels_support.cpp depth_filters_test.cpp mask_morphology_test.cpp
    shadow_interval_test.cpp segment_labels_test.cpp
  LIBS cellwatch_kernels)
