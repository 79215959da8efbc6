cellwatch_test(cellwatch_engine_tests
  SOURCES velocity_limit_test.cpp
  LIBS cellwatch_engine)
