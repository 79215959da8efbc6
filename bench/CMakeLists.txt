# Google Benchmark programs. The kernels bench shares the tests' random shapes (one source file,
# no test framework needed).
cellwatch_bench(cellwatch_kernels_bench
  SOURCES kernels_bench.cpp ${PROJECT_SOURCE_DIR}/tests/kernels/random_polytopes.cpp
  LIBS cellwatch_kernels)
