# Oracles (qhull's C interface, exhaustive feature searches) and random shapes for the property
# suites. Never Qhull::qhullcpp: it replaces qh_fprintf process-wide (see kernels/convex_hull.cpp).
# FCL's GJK is a second opinion for the distance suites (fcl_oracle.cpp; not in the product).
add_library(cellwatch_kernels_test_support STATIC random_polytopes.cpp polytope_oracles.cpp qhull_oracle.cpp hull_checks.cpp
  fcl_oracle.cpp)
cellwatch_defaults(cellwatch_kernels_test_support)
target_link_libraries(cellwatch_kernels_test_support PUBLIC cellwatch_kernels
  PRIVATE Qhull::qhull_r GTest::gtest Eigen3::Eigen ccd fcl)

cellwatch_test(cellwatch_kernels_tests
  SOURCES pose_test.cpp convex_polytope_test.cpp convex_hull_test.cpp convex_hull_2d_test.cpp quick_hull_test.cpp hull_template_test.cpp column_passes_test.cpp plane_tests_test.cpp row_interval_test.cpp support_point_test.cpp intersect_test.cpp distance_test.cpp allocation_counter.cpp
  LIBS cellwatch_kernels cellwatch_kernels_test_support)
cellwatch_test(cellwatch_image_kernels_tests
  SOURCES image_kernels_support.cpp allocation_counter.cpp depth_filters_test.cpp depth_pool_test.cpp
    mask_morphology_test.cpp shadow_interval_test.cpp segment_labels_test.cpp footprint_dilation_test.cpp
    enclosed_components_test.cpp shift_cost_test.cpp flying_pixel_resolution_test.cpp
  LIBS cellwatch_kernels)

# A binary that also loads libqhullcpp: the hull must fail safely there (see convex_hull.cpp).
cellwatch_test(cellwatch_kernels_qhullcpp_guard_tests
  SOURCES qhullcpp_guard_test.cpp
  LIBS cellwatch_kernels Qhull::qhullcpp)
target_link_options(cellwatch_kernels_qhullcpp_guard_tests PRIVATE -Wl,--no-as-needed)
