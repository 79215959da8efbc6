add_library(cellwatch_engine
  velocity_limit.cpp
  fusion.cpp
  collision_check.cpp
)
cellwatch_defaults(cellwatch_engine)
target_link_libraries(cellwatch_engine PUBLIC cellwatch_sensors PRIVATE TBB::tbb)
