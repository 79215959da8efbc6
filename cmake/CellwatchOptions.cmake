# Compiler settings shared by every cellwatch target: cellwatch_defaults(<target>).
add_library(cellwatch_flags INTERFACE)
target_compile_options(cellwatch_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(CELLWATCH_WERROR)
  target_compile_options(cellwatch_flags INTERFACE -Werror)
endif()
if(CELLWATCH_SANITIZE)
  # Assertions stay on (no NDEBUG). The optimisation level is per target (cellwatch_defaults).
  target_compile_options(cellwatch_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(cellwatch_flags INTERFACE -fsanitize=address,undefined)
endif()
# Source root on the include path: headers are included as "kernels/aabb.h", "engine/engine.h".
target_include_directories(cellwatch_flags INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

# cellwatch_defaults(<target> [COMPILE_QUICKLY]): the shared flags. In sanitizer builds code runs
# at -O1 (the sanitizers' own recommendation; at -O0 the Eigen-heavy property suites run 2-3x
# slower and the CI's sanitizer pass would not fit its budget), except COMPILE_QUICKLY targets
# (the command-line tool: little run time of its own, CLI11 doubles its compile time at -O1).
function(cellwatch_defaults target)
  cmake_parse_arguments(D "COMPILE_QUICKLY" "" "" ${ARGN})
  # Build-only: the flags are not part of an installed target's interface (a static build's
  # export set would otherwise need them).
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:cellwatch_flags>)
  if(CELLWATCH_SANITIZE AND NOT D_COMPILE_QUICKLY)
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()

# cellwatch_unity(<target>): the target's files compiled CELLWATCH_UNITY_BATCH at a time when
# CELLWATCH_UNITY is on. The headers they share (GoogleTest, nlohmann::json, Eigen) and their inline
# code are then parsed and generated once per batch instead of once per file: most of a test
# file's compile. Files of one batch share a translation unit, so their file-local names differ.
function(cellwatch_unity target)
  if(CELLWATCH_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${CELLWATCH_UNITY_BATCH})
  endif()
endfunction()

# cellwatch_test(<name> SOURCES ... LIBS ... [PROPERTIES key value ...]): one GoogleTest executable,
# registered with ctest (PROPERTIES: more ctest properties of its tests).
function(cellwatch_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  cellwatch_defaults(${name})
  cellwatch_unity(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} cellwatch_test_support GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "CELLWATCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}" ${T_PROPERTIES})
endfunction()

# cellwatch_bench(<name> SOURCES ... LIBS ...): one Google Benchmark program in bench/.
function(cellwatch_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  cellwatch_defaults(${name})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
endfunction()
