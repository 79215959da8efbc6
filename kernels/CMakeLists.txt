add_library(cellwatch_kernels
  pose.cpp
  convex_polytope.cpp
  convex_hull.cpp
  intersect.cpp
  distance.cpp
)
cellwatch_defaults(cellwatch_kernels)
target_link_libraries(cellwatch_kernels PUBLIC cellwatch_flags
  PRIVATE Eigen3::Eigen Qhull::qhull_r ccd fcl)
