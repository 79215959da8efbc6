add_executable(cellwatch
  main.cpp
  commands.cpp
  run_command.cpp
  cycle_log.cpp
  record_command.cpp
  replay_command.cpp
  recorded_input.cpp
  fusion_provenance.cpp
  picture_command.cpp
  render_command.cpp
  version_command.cpp
  robot_command.cpp
)
cellwatch_defaults(cellwatch)
target_include_directories(cellwatch SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
target_compile_definitions(cellwatch PRIVATE CELLWATCH_VERSION="${PROJECT_VERSION}")
target_link_libraries(cellwatch PRIVATE cellwatch_engine nlohmann_json::nlohmann_json)
