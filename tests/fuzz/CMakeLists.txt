# One libFuzzer harness per input parser (and the cycle itself), tests/fuzz/<target>_fuzz.cpp, each
# defining LLVMFuzzerTestOneInput; seeds and regression inputs in corpus/<target>/.
#   CELLWATCH_FUZZ=ON (clang, scripts/fuzz): fuzz_<target> is a libFuzzer
#   program, and the libraries it fuzzes carry libFuzzer's coverage instrumentation.
#   otherwise (GCC): fuzz_<target> replays its corpus (corpus_replay_main.cpp).
# Either way the ctest test fuzz.<target> runs every seed and past crash once under the build's
# sanitizers.
# target:library (the least each needs, so that the parsers' fuzzers build first)
set(CELLWATCH_FUZZ_TARGETS depth_png:sensors depth_npy:sensors calibration:sensors frame_set:sensors urdf:robot
    scenario:engine engine_process:engine)
if(CELLWATCH_FUZZ)
  # Coverage feedback (edges, comparisons) only where the inputs go, the harnesses included: the
  # tests and the tool are built as usual.
  foreach(lib kernels sensors robot engine)
    target_compile_options(cellwatch_${lib} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()
# The harnesses' shared files, compiled once for all seven (the corpus replayer's main() only
# without libFuzzer, which brings its own).
if(CELLWATCH_FUZZ)
  add_library(cellwatch_fuzz_support OBJECT fuzz_support.cpp)
  target_compile_options(cellwatch_fuzz_support PRIVATE -fsanitize=fuzzer-no-link)
else()
  add_library(cellwatch_fuzz_support OBJECT fuzz_support.cpp corpus_replay_main.cpp)
endif()
cellwatch_defaults(cellwatch_fuzz_support)
target_link_libraries(cellwatch_fuzz_support PRIVATE cellwatch_sensors)
target_compile_definitions(cellwatch_fuzz_support PRIVATE CELLWATCH_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
foreach(entry IN LISTS CELLWATCH_FUZZ_TARGETS)
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 t)
  list(GET entry 1 lib)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  add_executable(fuzz_${t} ${t}_fuzz.cpp)
  if(CELLWATCH_FUZZ)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    # -runs=0: every input of the corpus once, nothing mutated or written there; a failing input
    # is written to the build directory.
    add_test(NAME fuzz.${t} COMMAND fuzz_${t} -runs=0 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz.${t}- ${corpus})
  else()
    add_test(NAME fuzz.${t} COMMAND fuzz_${t} ${corpus})
  endif()
  set_tests_properties(fuzz.${t} PROPERTIES ENVIRONMENT
    "CELLWATCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  cellwatch_defaults(fuzz_${t})
  target_link_libraries(fuzz_${t} PRIVATE cellwatch_fuzz_support cellwatch_${lib})
endforeach()
