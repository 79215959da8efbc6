# The Python package `cellwatch` (one package, one layout): the pybind11 extension _cellwatch built
# here next to the package's Python files in <build>/python/cellwatch, its pytest suite run by ctest.

# An interpreter that has numpy, pybind11 and pytest (Debian's python3-*: /usr/bin/python3 when
# another python3, e.g. pyenv's, comes first on PATH).
if(NOT Python_EXECUTABLE)
  find_program(_cellwatch_path_python python3)
  foreach(candidate ${_cellwatch_path_python} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import numpy, pybind11, pytest, matplotlib" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(Python_EXECUTABLE ${candidate} CACHE FILEPATH "The Python of cellwatch's bindings")
      break()
    endif()
  endforeach()
  if(NOT Python_EXECUTABLE)
    message(FATAL_ERROR "No python3 with numpy, pybind11, pytest and matplotlib: run scripts/setup, set Python_EXECUTABLE, "
                        "or configure with -DCELLWATCH_BUILD_PYTHON=OFF")
  endif()
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
# `cellwatch analyze` runs cellwatch.analyze with the interpreter the extension is built for.
set_property(SOURCE ${PROJECT_SOURCE_DIR}/tools/analyze_command.cpp DIRECTORY ${PROJECT_SOURCE_DIR}/tools APPEND
             PROPERTY COMPILE_DEFINITIONS CELLWATCH_PYTHON_EXECUTABLE="${Python_EXECUTABLE}")

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/cellwatch)
pybind11_add_module(cellwatch_python MODULE NO_EXTRAS module.cpp)
cellwatch_defaults(cellwatch_python)
target_link_libraries(cellwatch_python PRIVATE cellwatch_engine)
file(RELATIVE_PATH python_to_lib ${CMAKE_INSTALL_PREFIX}/${CELLWATCH_PYTHON_INSTALL_DIR}/cellwatch
     ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(cellwatch_python PROPERTIES OUTPUT_NAME _cellwatch LIBRARY_OUTPUT_DIRECTORY ${package_dir}
                      CXX_VISIBILITY_PRESET hidden INSTALL_RPATH "$ORIGIN/${python_to_lib}")

file(GLOB py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cellwatch/*.py)
foreach(f IN LISTS py_sources)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${package_dir}/${name} COPYONLY)
endforeach()

install(TARGETS cellwatch_python LIBRARY DESTINATION ${CELLWATCH_PYTHON_INSTALL_DIR}/cellwatch)
install(FILES ${py_sources} DESTINATION ${CELLWATCH_PYTHON_INSTALL_DIR}/cellwatch)

if(CELLWATCH_BUILD_TESTS)
  set(env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} CELLWATCH_EXE=$<TARGET_FILE:cellwatch> PYTHONDONTWRITEBYTECODE=1)
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    list(APPEND env CELLWATCH_DEBUG_BUILD=1)  # end-to-end tests run fewer cycles (as property_cases does)
  endif()
  if(CELLWATCH_SANITIZE)
    # The interpreter is not instrumented: the ASan runtime must be loaded first, with libstdc++
    # beside it (else its __cxa_throw interceptor finds no real one: a CHECK failure at the first
    # C++ throw), and Python's own allocations at exit are not leaks of cellwatch's.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE libasan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE libstdcxx
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND env "LD_PRELOAD=${libasan} ${libstdcxx}" ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
  endif()
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
endif()
