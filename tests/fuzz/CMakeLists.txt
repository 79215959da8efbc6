# One libFuzzer harness per input parser (and the cycle itself), tests/fuzz/<target>_fuzz.cpp, each
# defining LLVMFuzzerTestOneInput; seeds and regression inputs in corpus/<target>/.
#   CELLWATCH_FUZZ=ON (clang, scripts/fuzz): fuzz_<target> is a libFuzzer program.
#   otherwise: fuzz_<target> replays its corpus (corpus_replay_main.cpp), a ctest test, so the
#   normal and sanitizer builds run every harness over every seed and past crash.
# target:library (the least each needs, so that the parsers' fuzzers build first)
set(CELLWATCH_FUZZ_TARGETS depth_png:sensors depth_npy:sensors calibration:sensors frame_set:sensors urdf:robot
    scenario:engine engine_process:engine)
foreach(entry IN LISTS CELLWATCH_FUZZ_TARGETS)
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 t)
  list(GET entry 1 lib)
  if(CELLWATCH_FUZZ)
    add_executable(fuzz_${t} ${t}_fuzz.cpp fuzz_support.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} ${t}_fuzz.cpp fuzz_support.cpp corpus_replay_main.cpp)
    add_test(NAME fuzz.${t} COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set_tests_properties(fuzz.${t} PROPERTIES ENVIRONMENT
      "CELLWATCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
  cellwatch_defaults(fuzz_${t})
  target_link_libraries(fuzz_${t} PRIVATE cellwatch_${lib})
  target_compile_definitions(fuzz_${t} PRIVATE CELLWATCH_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
endforeach()
