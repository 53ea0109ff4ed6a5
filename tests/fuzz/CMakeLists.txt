# libFuzzer targets (clang only): -DCMAKE_CXX_COMPILER=clang++ -DPCOFM_BUILD_FUZZERS=ON.
# The readers are compiled straight into the target, so the rest of the library
# (CGAL, Ceres) need not be built with the fuzzing instrumentation.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PCOFM_BUILD_FUZZERS needs clang (libFuzzer)")
endif()
file(GLOB PCOFM_READER_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/lib/src/mesh_io*.cpp ${PROJECT_SOURCE_DIR}/lib/src/atomic_file.cpp
  ${PROJECT_SOURCE_DIR}/lib/src/mesh_validation.cpp)
add_executable(mesh_reader_fuzzer mesh_reader_fuzzer.cpp ${PCOFM_READER_SOURCES})
target_include_directories(mesh_reader_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/lib/include)
target_compile_options(mesh_reader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined -g)
target_link_options(mesh_reader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(mesh_reader_fuzzer PRIVATE Eigen3::Eigen glog::glog LibLZMA::LibLZMA pcofm_warnings)
