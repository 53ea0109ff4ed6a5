# Google Benchmark programs: one per *_bench.cpp, built with -DPCOFM_BUILD_BENCHMARKS=ON.
# They read benchmark meshes from PCOFM_DATA_DIR (default ../shared/data) and are
# not part of the test suite.
find_package(benchmark REQUIRED)
file(GLOB PCOFM_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${PCOFM_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pcofm pcofm_tools benchmark::benchmark pcofm_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)  # shift_invert_bench
endforeach()

# Not a Google Benchmark: writes TOSCA or SCAPE at another resolution and
# triangulation, ground truth carried over, for `pcofm bench --manifest`.
add_executable(remesh_dataset remesh_dataset.cpp)
target_link_libraries(remesh_dataset PRIVATE pcofm pcofm_tools pcofm_warnings)
