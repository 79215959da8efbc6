cellwatch_test(cellwatch_render_command_tests SOURCES render_command_test.cpp LIBS cellwatch_robot)
target_compile_definitions(cellwatch_render_command_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>")
add_dependencies(cellwatch_render_command_tests cellwatch)
cellwatch_test(cellwatch_run_command_tests SOURCES run_command_test.cpp LIBS nlohmann_json::nlohmann_json cellwatch_geometry_file)
target_compile_definitions(cellwatch_run_command_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>")
add_dependencies(cellwatch_run_command_tests cellwatch)
cellwatch_test(cellwatch_picture_command_tests SOURCES picture_command_test.cpp LIBS octomap octomath)
target_compile_definitions(cellwatch_picture_command_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>")
add_dependencies(cellwatch_picture_command_tests cellwatch)
cellwatch_test(cellwatch_check_command_tests SOURCES check_command_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(cellwatch_check_command_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>")
add_dependencies(cellwatch_check_command_tests cellwatch)
cellwatch_test(cellwatch_replay_command_tests SOURCES replay_command_test.cpp LIBS nlohmann_json::nlohmann_json cellwatch_geometry_file)
target_compile_definitions(cellwatch_replay_command_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>")
add_dependencies(cellwatch_replay_command_tests cellwatch)
cellwatch_test(cellwatch_serve_command_tests SOURCES serve_command_test.cpp LIBS nlohmann_json::nlohmann_json cellwatch_geometry_file)
target_compile_definitions(cellwatch_serve_command_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>")
add_dependencies(cellwatch_serve_command_tests cellwatch)
cellwatch_test(cellwatch_live_input_tests SOURCES live_input_test.cpp LIBS cellwatch_input)
# The page of `cellwatch view`, opened in headless Chromium (skipped, and reported as skipped, without it).
cellwatch_test(cellwatch_view_command_tests SOURCES view_command_test.cpp LIBS nlohmann_json::nlohmann_json PNG::PNG cellwatch_geometry_file
               PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
target_compile_definitions(cellwatch_view_command_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>")
add_dependencies(cellwatch_view_command_tests cellwatch)
cellwatch_test(cellwatch_explain_command_tests SOURCES explain_command_test.cpp LIBS cellwatch_sensors)
target_compile_definitions(cellwatch_explain_command_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>")
add_dependencies(cellwatch_explain_command_tests cellwatch)
# `cellwatch analyze`: the Python package's cellwatch.analyze (skipped without the package; in a
# sanitizer build the extension would need the ASan runtime preloaded, as python.pytest does).
cellwatch_test(cellwatch_analyze_command_tests SOURCES analyze_command_test.cpp LIBS nlohmann_json::nlohmann_json PNG::PNG cellwatch_geometry_file
               PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
target_compile_definitions(cellwatch_analyze_command_tests PRIVATE CELLWATCH_BINARY="$<TARGET_FILE:cellwatch>"
  CELLWATCH_TEST_ANALYZE=$<AND:$<BOOL:${CELLWATCH_BUILD_PYTHON}>,$<NOT:$<BOOL:${CELLWATCH_SANITIZE}>>>)
add_dependencies(cellwatch_analyze_command_tests cellwatch)
if(CELLWATCH_BUILD_PYTHON)
  add_dependencies(cellwatch_analyze_command_tests cellwatch_python)
endif()
# The dump's geometry file: written from the engine's cycles and read back.
cellwatch_test(cellwatch_geometry_file_tests SOURCES geometry_file_test.cpp LIBS cellwatch_geometry_file nlohmann_json::nlohmann_json)
