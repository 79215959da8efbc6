# cmake -P: install BUILD_DIR into WORK_DIR/prefix, build EXAMPLE_DIR against it in WORK_DIR/build,
# run it on the installed paper cell and check that it found the installed data, not the source tree's.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# Only the public headers' closure: no private stage header (e.g. the engine's own .cpp companions).
foreach(h engine/engine.h engine/scenario.h engine/report_json.h sensors/cell_simulation.h robot/simulated_robot.h)
  if(NOT EXISTS ${prefix}/include/${h})
    message(FATAL_ERROR "not installed: include/${h}")
  endif()
endforeach()
foreach(h engine/engine.cpp tools/cycle_log.h kernels/stencil3x3-inl.h)
  if(EXISTS ${prefix}/include/${h})
    message(FATAL_ERROR "installed but not public: include/${h}")
  endif()
endforeach()

set(launcher "")
if(CXX_LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
run("configure the example" ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${launcher})
run("build the example" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)

# The installed command runs from the prefix too.
run("cellwatch version" ${prefix}/bin/cellwatch version)

run("the example" ${CMAKE_COMMAND} -E env --unset=CELLWATCH_DATA_DIR
    ${WORK_DIR}/build/cellwatch_consumer ${prefix}/share/cellwatch/scenarios/paper_cell.yaml 3)
message("${out}")
string(FIND "${out}" "data: ${prefix}/share/cellwatch/data\n" at)
if(at LESS 0)
  message(FATAL_ERROR "the installed library did not find the installed data")
endif()
if(NOT out MATCHES "cycle 2 t=0.133 (safe|UNSAFE)" OR NOT out MATCHES "\n{\"[^\n]*\"safe\":")
  message(FATAL_ERROR "the example did not run three cycles and print the last one's JSON line")
endif()

# The installed Python package is importable and finds the installed data too (not in sanitizer
# builds: there the extension needs the ASan runtime preloaded, which python.pytest covers).
if(PYTHON AND NOT SANITIZE)
  run("the installed Python package" ${CMAKE_COMMAND} -E env --unset=CELLWATCH_DATA_DIR
      PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON} -c "import cellwatch\nprint(cellwatch.__file__)\nprint(cellwatch.data_directory())")
  string(FIND "${out}" "${prefix}/${PYTHON_DIR}/cellwatch/__init__.py\n${prefix}/share/cellwatch/data\n" at)
  if(at LESS 0)
    message(FATAL_ERROR "the installed Python package is not the one imported or did not find the installed data:\n${out}")
  endif()
endif()
