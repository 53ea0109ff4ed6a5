# The InstallConsumer test: install the current build tree into a fresh prefix,
# then configure, build and run tests/install_consumer against that prefix.
# cmake -DREPO_DIR=... -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCXX_COMPILER=...
#       [-DLAUNCHER=ccache] [-DBUILD_TYPE=] -P run_test.cmake
foreach(var REPO_DIR BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER)
  if(NOT ${var})
    message(FATAL_ERROR "run_test.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
run("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

foreach(f include/pcofm/symmetry/pipeline.h include/pcofm/manifolds/orthogonal_group.h
          lib/cmake/pcofm/pcofmConfig.cmake lib/cmake/pcofm/pcofmConfigVersion.cmake
          lib/cmake/pcofm/pcofmTargets.cmake)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "the install lacks ${f}")
  endif()
endforeach()
# The package must not point back into the source or build tree.
file(GLOB cmake_files "${prefix}/lib/cmake/pcofm/*.cmake")
foreach(f ${cmake_files})
  file(READ "${f}" text)
  foreach(tree "${REPO_DIR}" "${BUILD_DIR}")
    string(FIND "${text}" "${tree}/" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${f} refers to ${tree}")
    endif()
  endforeach()
endforeach()

# The consumer's one file is built without optimisation: it only calls into the
# (optimised) library, and pcofm's headers cost ~15 s of template work per
# translation unit at -O0, three times that at -O2.
set(configure_args -S "${SOURCE_DIR}" -B "${WORK_DIR}/build" "-DCMAKE_PREFIX_PATH=${prefix}"
    "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE)
if(LAUNCHER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
run("configure" ${CMAKE_COMMAND} ${configure_args})
string(FIND "${last_output}" "from ${prefix}/" at)
if(at EQUAL -1)
  message(FATAL_ERROR "find_package(pcofm) did not use the new prefix:\n${last_output}")
endif()
run("build" ${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("run" "${WORK_DIR}/build/consumer")
message(STATUS "${last_output}")
