# libFuzzer targets (clang only): -DCMAKE_CXX_COMPILER=clang++ -DPCOFM_BUILD_FUZZERS=ON.
# The parsers are compiled straight into each target, so the rest of the library
# (CGAL, Ceres) need not be built with the fuzzing instrumentation.
#   mesh_fuzzer        first byte picks the format (auto, off, obj, ply, stl)
#   off_fuzzer, obj_fuzzer, ply_fuzzer, stl_fuzzer   one reader each (ASCII and binary)
#   options_fuzzer     options files, JSON and YAML
# Seed corpora: tests/data/fuzz/<target>/ (also replayed by fuzz_regression_test).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PCOFM_BUILD_FUZZERS needs clang (libFuzzer)")
endif()
file(GLOB PCOFM_READER_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/lib/src/mesh/mesh_io*.cpp ${PROJECT_SOURCE_DIR}/lib/src/mesh/atomic_file.cpp
  ${PROJECT_SOURCE_DIR}/lib/src/mesh/mesh_validation.cpp)

# fuzz_targets.h includes options.h, so pipeline.h and the solver headers
# (header-only use of Ceres).
function(pcofm_fuzz_flags name)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_SOURCE_DIR}/lib/src
                             ${PROJECT_SOURCE_DIR}/tests
                             ${PROJECT_SOURCE_DIR}/manifolds/include
                             $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_libraries(${name} PRIVATE Eigen3::Eigen glog::glog LibLZMA::LibLZMA
                        nlohmann_json::nlohmann_json pcofm_warnings)
endfunction()

# The parsers, compiled once for all targets.
add_library(pcofm_fuzz_readers OBJECT ${PCOFM_READER_SOURCES})
pcofm_fuzz_flags(pcofm_fuzz_readers)
add_library(pcofm_fuzz_options OBJECT ${PROJECT_SOURCE_DIR}/lib/src/symmetry/options.cpp)
pcofm_fuzz_flags(pcofm_fuzz_options)

function(pcofm_add_fuzzer name)
  add_executable(${name} ${ARGN})
  pcofm_fuzz_flags(${name})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

pcofm_add_fuzzer(mesh_fuzzer mesh_fuzzer.cpp $<TARGET_OBJECTS:pcofm_fuzz_readers>)
foreach(fmt off obj ply stl)
  string(SUBSTRING ${fmt} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${fmt} 1 -1 rest)
  pcofm_add_fuzzer(${fmt}_fuzzer mesh_fuzzer.cpp $<TARGET_OBJECTS:pcofm_fuzz_readers>)
  target_compile_definitions(${fmt}_fuzzer PRIVATE PCOFM_FUZZ_FORMAT=k${first}${rest})
endforeach()
pcofm_add_fuzzer(options_fuzzer options_fuzzer.cpp $<TARGET_OBJECTS:pcofm_fuzz_options>
                 $<TARGET_OBJECTS:pcofm_fuzz_readers>)
# The option declarations name the solvers (SolverName, solvers.cpp) and YAML is
# yaml-cpp's: the rest comes from the library, uninstrumented.
target_link_libraries(options_fuzzer PRIVATE pcofm yaml-cpp)
