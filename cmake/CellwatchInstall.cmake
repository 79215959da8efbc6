# `cmake --install`: the libraries (exported as cellwatch::kernels, ::sensors, ::robot, ::engine),
# the public headers, the `cellwatch` command, the robot data, the scenarios and the package config
# (find_package(cellwatch)).
include(CMakePackageConfigHelpers)

set(CELLWATCH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cellwatch CACHE STRING
    "Where the package config goes, relative to the prefix")
set(CELLWATCH_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/cellwatch CACHE STRING
    "Where data/ and scenarios/ go, relative to the prefix (data_directory() looks there)")

# The headers a consumer includes; everything they include from the source tree is installed with
# them (cellwatch_public_headers), nothing else.
set(CELLWATCH_PUBLIC_HEADERS
  engine/engine.h          # the façade: EngineConfig, SensorFrame, CycleInput, Engine
  engine/scenario.h        # load_scenario, make_engine_config
  engine/report_json.h     # the JSON Lines report
  sensors/config_error.h   # what construction and loading throw
  robot/model_library.h    # builtin robot models, data_directory()
  sensors/cell_simulation.h  # simulated depth frames of a scenario's cell
  robot/simulated_robot.h    # the scenario's robot moving along its trajectory
)

# The closure of `headers` over their #include "..." lines that name files of the source tree.
# Re-run when one of them changes, so a new include is installed too.
function(cellwatch_public_headers out)
  set(todo ${ARGN})
  set(done "")
  while(todo)
    list(POP_FRONT todo h)
    if(h IN_LIST done)
      continue()
    endif()
    list(APPEND done ${h})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${h})
    file(STRINGS ${PROJECT_SOURCE_DIR}/${h} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" inc "${line}")
      if(EXISTS ${PROJECT_SOURCE_DIR}/${inc})
        list(APPEND todo ${inc})
      endif()
    endforeach()
  endwhile()
  list(SORT done)
  set(${out} ${done} PARENT_SCOPE)
endfunction()

# cellwatch_install_library(<target> <export name>): installed and exported as cellwatch::<name>.
function(cellwatch_install_library target name)
  # Installed, the libraries find each other next to themselves.
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} INSTALL_RPATH "$ORIGIN")
  # Shared: calls within a library may still be inlined (nobody interposes cellwatch's symbols).
  if(BUILD_SHARED_LIBS)
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  target_include_directories(${target} INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Sanitized libraries need the sanitizer runtime first in the consumer's link.
  if(CELLWATCH_SANITIZE)
    target_link_options(${target} INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
  endif()
  add_library(cellwatch::${name} ALIAS ${target})
  install(TARGETS ${target} EXPORT cellwatchTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# The installed programs find the installed libraries relative to themselves.
file(RELATIVE_PATH _cellwatch_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CELLWATCH_INSTALL_RPATH "$ORIGIN/${_cellwatch_bin_to_lib}")

function(cellwatch_install_package)
  cellwatch_public_headers(headers ${CELLWATCH_PUBLIC_HEADERS})
  foreach(h IN LISTS headers)
    get_filename_component(dir ${h} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir})
  endforeach()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CELLWATCH_INSTALL_DATADIR}/data)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${CELLWATCH_INSTALL_DATADIR}/scenarios)

  install(EXPORT cellwatchTargets NAMESPACE cellwatch:: DESTINATION ${CELLWATCH_INSTALL_CMAKEDIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cellwatchConfig.cmake.in
    ${PROJECT_BINARY_DIR}/cellwatchConfig.cmake
    INSTALL_DESTINATION ${CELLWATCH_INSTALL_CMAKEDIR}
    PATH_VARS CELLWATCH_INSTALL_DATADIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/cellwatchConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/cellwatchConfig.cmake ${PROJECT_BINARY_DIR}/cellwatchConfigVersion.cmake
          DESTINATION ${CELLWATCH_INSTALL_CMAKEDIR})
endfunction()
