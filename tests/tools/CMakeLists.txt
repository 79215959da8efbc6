# The command-line tool's suites, one binary (compiled in unity batches, like every test binary:
# each file here includes GoogleTest and nlohmann::json, which cost most of its compile). Most run
# the built `cellwatch` (CELLWATCH_BINARY). The `cellwatch view` page opens in headless Chromium
# and `cellwatch analyze` needs the Python package: both skip, reported as skipped, without them.
cellwatch_test(cellwatch_tools_tests
  SOURCES
    analyze_command_test.cpp
    check_command_test.cpp
    explain_command_test.cpp
    geometry_file_test.cpp
    live_input_test.cpp
    picture_command_test.cpp
    render_command_test.cpp
    replay_command_test.cpp
    run_command_test.cpp
    serve_command_test.cpp
    view_command_test.cpp
  LIBS cellwatch_input cellwatch_geometry_file cellwatch_robot nlohmann_json::nlohmann_json PNG::PNG octomap octomath
  PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# `cellwatch analyze`'s test runs the Python package's cellwatch.analyze, not in sanitizer builds
# (the extension would need the ASan runtime preloaded, as python.pytest does).
target_compile_definitions(cellwatch_tools_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>"
  CELLWATCH_TEST_ANALYZE=$<AND:$<BOOL:${CELLWATCH_BUILD_PYTHON}>,$<NOT:$<BOOL:${CELLWATCH_SANITIZE}>>>)
add_dependencies(cellwatch_tools_tests cellwatch)
if(CELLWATCH_BUILD_PYTHON)
  add_dependencies(cellwatch_tools_tests cellwatch_python)
endif()
