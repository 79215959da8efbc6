# The example consumer (consumer/) is its own project, built against the *installed* package: the
# test installs this build into a prefix inside the build directory, configures and builds the
# example out of the source tree against it, and runs it on the installed paper cell.
if(CELLWATCH_BUILD_TESTS)
  add_test(NAME install.example_consumer
           COMMAND ${CMAKE_COMMAND}
             -DBUILD_DIR=${PROJECT_BINARY_DIR}
             -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-test
             -DEXAMPLE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
             -DGENERATOR=${CMAKE_GENERATOR}
             -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
             -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
             -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
             "-DPYTHON=$<$<BOOL:${CELLWATCH_BUILD_PYTHON}>:${Python_EXECUTABLE}>"
             -DPYTHON_DIR=${CELLWATCH_PYTHON_INSTALL_DIR}
             -DSANITIZE=${CELLWATCH_SANITIZE}
             -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
  # It installs the whole build; nothing else writes there.
  set_tests_properties(install.example_consumer PROPERTIES TIMEOUT 300 RESOURCE_LOCK cellwatch_install)
endif()
