cmake_minimum_required(VERSION 3.25)
project(cellwatch VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the tests' property suites scale with the build type.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CELLWATCH_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(CELLWATCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CELLWATCH_BUILD_TESTS "Build the GoogleTest suites" ON)
# The test binaries' and the `cellwatch` tool's files compiled in batches (CMake's unity builds;
# README "Test"): CI's two builds spend most of their time compiling those. OFF compiles file by
# file (quicker rebuilds after editing one file).
option(CELLWATCH_UNITY "Compile the test binaries and the cellwatch tool in batches (unity builds)" ON)
set(CELLWATCH_UNITY_BATCH 8 CACHE STRING "Files per unity batch (CELLWATCH_UNITY)")
option(CELLWATCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(CELLWATCH_BUILD_PYTHON "Build the Python bindings (python/, pybind11)" ON)
set(CELLWATCH_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the cellwatch Python package goes, relative to the prefix (`cellwatch analyze` looks there too)")
# libFuzzer (clang only): the harnesses of tests/fuzz/ become libFuzzer programs and the libraries
# they fuzz get libFuzzer's coverage instrumentation; implies CELLWATCH_SANITIZE (unless
# CELLWATCH_FUZZ_SANITIZE is OFF). Everything else
# builds as usual, so one build runs the tests under ASan+UBSan and fuzzes (scripts/fuzz; CI's
# sanitizer pass, README "Test").
option(CELLWATCH_FUZZ "Build the libFuzzer harnesses as fuzzers, with ASan and UBSan (clang)" OFF)
# OFF: the fuzzers without ASan and UBSan, for long runs (scripts/fuzz's FUZZ_SANITIZE=0: 2-3 times
# the executions per CPU second; crashes, traps, escaped exceptions and the memory limit still
# stop it, memory errors only when they crash).
option(CELLWATCH_FUZZ_SANITIZE "CELLWATCH_FUZZ builds everything with ASan and UBSan" ON)
if(CELLWATCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CELLWATCH_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "-DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  if(CELLWATCH_FUZZ_SANITIZE)
    set(CELLWATCH_SANITIZE ON)
  endif()
endif()
# Shared libraries, so that installed code finds its data relative to itself (data_directory())
# and the Python extension and C++ programs share one copy of the engine.
option(BUILD_SHARED_LIBS "Build cellwatch's libraries as shared libraries" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CellwatchOptions)
include(CellwatchDependencies)
include(CellwatchInstall)

if(CELLWATCH_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# Dependencies point one way: tools, bench -> engine -> robot -> sensors -> kernels.
foreach(dir kernels sensors robot engine tools bench tests python examples)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    if((dir STREQUAL "tests" AND NOT CELLWATCH_BUILD_TESTS) OR
       (dir STREQUAL "bench" AND NOT CELLWATCH_BUILD_BENCH AND NOT CELLWATCH_BUILD_TESTS) OR
       (dir STREQUAL "python" AND NOT CELLWATCH_BUILD_PYTHON))
      continue()
    endif()
    add_subdirectory(${dir})
  endif()
endforeach()

# The fuzzers without the tests (tests/ adds tests/fuzz otherwise).
if(CELLWATCH_FUZZ AND NOT CELLWATCH_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
cellwatch_install_package()
