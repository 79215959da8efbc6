# The peer pipeline (bench/peer_pipeline.h; the library is bench/'s, also built without the benches).
cellwatch_test(cellwatch_peer_tests
  SOURCES peer_pipeline_test.cpp
  LIBS cellwatch_peer fcl octomap octomath)
