cmake_minimum_required(VERSION 3.18)
project(pcofm VERSION 0.1.0 LANGUAGES CXX)

# pcofm: global intrinsic reflectional symmetry of triangle meshes via
# properly-constrained orthonormal functional maps.

option(PCOFM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PCOFM_BUILD_APP "Build the pcofm program (app/)" ON)
option(PCOFM_BUILD_EXAMPLES "Build the API examples (examples/)" ON)
option(PCOFM_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(PCOFM_BUILD_PYTHON "Build the Python module (pybind11)" OFF)
option(PCOFM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PCOFM_BUILD_FUZZERS "Build libFuzzer targets (requires clang)" OFF)
# The generated shapes (`pcofm make-shape`, pcofm::MakeShape) mesh implicit surfaces with
# CGAL Mesh_3: the longest file of the build (about 100 s of one core). scripts/demo.sh
# configures a new tree without it; scripts/test.sh turns it on in the same tree. The
# tests, the examples and the Python module need it.
option(PCOFM_WITH_MESHER "Build the shape generators' mesher (CGAL Mesh_3)" ON)
if(NOT PCOFM_WITH_MESHER AND (PCOFM_BUILD_TESTS OR PCOFM_BUILD_PYTHON))
  message(FATAL_ERROR "PCOFM_BUILD_TESTS and PCOFM_BUILD_PYTHON need PCOFM_WITH_MESHER=ON "
                      "(the tests and the module use the generated shapes)")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# A static library's objects need no other library built first: the manifolds, the
# library and the tools compile side by side (a 2-core build no longer waits for
# each library in turn).
set(CMAKE_OPTIMIZE_DEPENDENCIES ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(glog REQUIRED)
find_package(spectra REQUIRED)
find_package(CGAL REQUIRED)
find_package(nanoflann REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)  # options files (options.h)
find_package(LibLZMA REQUIRED)
find_package(Threads REQUIRED)
# CHOLMOD (SuiteSparse) ships no CMake config on Debian 12.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(pcofm_cholmod INTERFACE)
target_include_directories(pcofm_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(pcofm_cholmod INTERFACE ${CHOLMOD_LIBRARY})

# Dense products through OpenBLAS where it is installed (cmake/blas.cmake).
include(cmake/blas.cmake)

# Warnings for our own targets only.
add_library(pcofm_warnings INTERFACE)
target_compile_options(pcofm_warnings INTERFACE -Wall -Wextra)

if(PCOFM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen turns off its "malloc is already 16-byte aligned" fast path under
  # __SANITIZE_ADDRESS__ and then frees with handmade_aligned_free, which reads the
  # word before the block. Matrices allocated inside the (uninstrumented) Debian
  # libceres with plain malloc and freed in our code would then be reported as a
  # heap-buffer-overflow. glibc x86-64 malloc is 16-byte aligned and we do not raise
  # EIGEN_MAX_ALIGN_BYTES, so keep the same allocation ABI as libceres.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
# Test time limits are multiplied by this: the sanitized suite runs 3-10x slower.
if(PCOFM_SANITIZE)
  set(PCOFM_TIMEOUT_SCALE 5)
else()
  set(PCOFM_TIMEOUT_SCALE 1)
endif()
math(EXPR _pcofm_t60 "60 * ${PCOFM_TIMEOUT_SCALE}")
math(EXPR _pcofm_t120 "120 * ${PCOFM_TIMEOUT_SCALE}")
math(EXPR _pcofm_t300 "300 * ${PCOFM_TIMEOUT_SCALE}")

# Before any subdirectory, so that examples/ and python/ can register tests too.
if(PCOFM_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(manifolds)
add_subdirectory(lib)
if(PCOFM_BUILD_APP)
  add_subdirectory(app)
endif()
if(PCOFM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PCOFM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(PCOFM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# cmake --install: headers, library, CLI, pcofmConfig.cmake.
include(cmake/install.cmake)
if(PCOFM_BUILD_BENCHMARKS)
  add_subdirectory(tests/bench)
endif()
if(PCOFM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
