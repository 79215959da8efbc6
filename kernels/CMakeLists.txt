add_library(cellwatch_kernels
  pose.cpp
  convex_polytope.cpp
  convex_hull.cpp
  convex_hull_2d.cpp
  degenerate_hull.cpp
  quick_hull.cpp
  hull_template.cpp
  column_passes.cpp
  plane_tests.cpp
  support_point.cpp
  row_interval.cpp
  exact_predicates.cpp
  intersect.cpp
  distance.cpp
  footprint_dilation.cpp
  footprint_dilation_reference.cpp
  # Image kernels (SIMD via Highway runtime dispatch, scalar references alongside).
  simd_targets.cpp
  depth_filters.cpp
  depth_filters_reference.cpp
  depth_pool.cpp
  flying_pixel_resolution.cpp
  mask_morphology.cpp
  mask_morphology_reference.cpp
  shadow_interval.cpp
  shadow_interval_reference.cpp
  segment_labels.cpp
  shift_cost.cpp
  shift_cost_reference.cpp
)
cellwatch_defaults(cellwatch_kernels)
cellwatch_install_library(cellwatch_kernels kernels)
target_link_libraries(cellwatch_kernels PUBLIC $<BUILD_INTERFACE:cellwatch_flags>
  PRIVATE Qhull::qhull_r ccd hwy::hwy)
# SIMD kernels and their scalar references must round alike, and the exact predicates' error-free
# transformations need plain products: no fused multiply-add contraction.
set_source_files_properties(
  exact_predicates.cpp depth_filters.cpp depth_filters_reference.cpp shadow_interval.cpp shadow_interval_reference.cpp
  shift_cost.cpp shift_cost_reference.cpp
  column_passes.cpp plane_tests.cpp row_interval.cpp support_point.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
