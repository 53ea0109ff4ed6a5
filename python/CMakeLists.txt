# The Python module `pcofm` (pybind11 + numpy), built with -DPCOFM_BUILD_PYTHON=ON.
#
# Layout in the build tree (importable with PYTHONPATH=<build>/python):
#   <build>/python/pcofm/__init__.py   the Python layer (python/pcofm/*.py, copied)
#   <build>/python/pcofm/_pcofm*.so    the extension (python/src/*.cpp)
# Tests: python/tests (pytest), python/examples (run with MPLBACKEND=Agg).

# Debian's python3-numpy / python3-pytest belong to /usr/bin/python3; a
# pyenv or conda python3 earlier on PATH would build a module it cannot test.
# -DPython_EXECUTABLE=... picks another interpreter.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(PCOFM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
file(GLOB PCOFM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO (a slow serial link on 2 cores for no measurable gain: the work is
# in the static library, built without LTO) and no stripping.
pybind11_add_module(pcofm_python NO_EXTRAS ${PCOFM_PYTHON_SOURCES})
set_target_properties(pcofm_python PROPERTIES
  OUTPUT_NAME _pcofm
  LIBRARY_OUTPUT_DIRECTORY ${PCOFM_PYTHON_DIR}/pcofm)
target_link_libraries(pcofm_python PRIVATE pcofm pcofm_tools pcofm_warnings)

# The pure-Python part, copied next to the extension at build time.
file(GLOB PCOFM_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pcofm/*.py)
set(PCOFM_PYTHON_COPIES)
foreach(f ${PCOFM_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${PCOFM_PYTHON_DIR}/pcofm/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${PCOFM_PYTHON_DIR}/pcofm/${name}
    DEPENDS ${f} COMMENT "Copying python/pcofm/${name}")
  list(APPEND PCOFM_PYTHON_COPIES ${PCOFM_PYTHON_DIR}/pcofm/${name})
endforeach()
add_custom_target(pcofm_python_files ALL DEPENDS ${PCOFM_PYTHON_COPIES})
add_dependencies(pcofm_python pcofm_python_files)

# cmake --install: <prefix>/<PCOFM_PYTHON_INSTALL_DIR>/pcofm.
set(PCOFM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the pcofm Python package, relative to the prefix")
install(TARGETS pcofm_python LIBRARY DESTINATION ${PCOFM_PYTHON_INSTALL_DIR}/pcofm)
install(FILES ${PCOFM_PYTHON_FILES} DESTINATION ${PCOFM_PYTHON_INSTALL_DIR}/pcofm)

if(PCOFM_BUILD_TESTS)
  # One ctest per test file, so that ctest -j runs them side by side.
  file(GLOB PCOFM_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  set(PCOFM_PYTEST_ENV "PYTHONPATH=${PCOFM_PYTHON_DIR}" "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
  if(TARGET pcofm_cli)
    # Tests comparing with the CLI (same messages, same report) need it.
    list(APPEND PCOFM_PYTEST_ENV "PCOFM_CLI=$<TARGET_FILE:pcofm_cli>")
  endif()
  foreach(t ${PCOFM_PYTESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT ${_pcofm_t300} ENVIRONMENT "${PCOFM_PYTEST_ENV}")
  endforeach()
  # pip install . / pip wheel . into a fresh venv, reusing this build tree (issue 17).
  add_test(NAME python.pip_install
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/pip_install.sh ${Python_EXECUTABLE}
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip_install)
  set_tests_properties(python.pip_install PROPERTIES TIMEOUT ${_pcofm_t300})
  # The worked example of docs/python.md, headless.
  add_test(NAME python.example_detect_and_plot
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/detect_and_plot.py
            --out ${CMAKE_CURRENT_BINARY_DIR}/detect_and_plot.png
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.example_detect_and_plot PROPERTIES TIMEOUT ${_pcofm_t300}
    ENVIRONMENT "${PCOFM_PYTEST_ENV}")
endif()
