# One libFuzzer harness per input parser (and the cycle itself), tests/fuzz/<target>_fuzz.cpp, each
# defining LLVMFuzzerTestOneInput; seeds and regression inputs in corpus/<target>/.
#   CELLWATCH_FUZZ=ON (clang, scripts/fuzz): fuzz_<target> is a libFuzzer program.
#   otherwise: fuzz_<target> replays its corpus (corpus_replay_main.cpp), a ctest test, so the
#   normal and sanitizer builds run every harness over every seed and past crash.
set(CELLWATCH_FUZZ_TARGETS depth_png depth_npy calibration scenario urdf frame_set engine_process)
foreach(t IN LISTS CELLWATCH_FUZZ_TARGETS)
  if(CELLWATCH_FUZZ)
    add_executable(fuzz_${t} ${t}_fuzz.cpp fuzz_support.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} ${t}_fuzz.cpp fuzz_support.cpp corpus_replay_main.cpp)
    add_test(NAME fuzz.${t} COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set_tests_properties(fuzz.${t} PROPERTIES ENVIRONMENT "CELLWATCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
  cellwatch_defaults(fuzz_${t})
  target_link_libraries(fuzz_${t} PRIVATE cellwatch_engine)
  target_compile_definitions(fuzz_${t} PRIVATE CELLWATCH_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
endforeach()
