# The peer pipeline (bench/peer_pipeline.h) is compiled in here too: builds without the benches
# (the sanitizer build) still test it.
cellwatch_test(cellwatch_peer_tests
  SOURCES peer_pipeline_test.cpp ${PROJECT_SOURCE_DIR}/bench/peer_pipeline.cpp
  LIBS cellwatch_engine fcl octomap octomath)
