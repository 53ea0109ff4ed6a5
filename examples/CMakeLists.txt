file(GLOB PCOFM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(pcofm_cli ${PCOFM_CLI_SOURCES})
set_target_properties(pcofm_cli PROPERTIES OUTPUT_NAME pcofm)
target_link_libraries(pcofm_cli PRIVATE pcofm pcofm_warnings glog::glog nlohmann_json::nlohmann_json Threads::Threads)

# API examples, each run as a test on a small generated shape.
foreach(example swap_constraints compare_solvers embed)
  add_executable(example_${example} ${CMAKE_CURRENT_SOURCE_DIR}/${example}/main.cpp)
  target_link_libraries(example_${example} PRIVATE pcofm pcofm_warnings)
  if(PCOFM_BUILD_TESTS)
    add_test(NAME example.${example} COMMAND example_${example})
    set_tests_properties(example.${example} PROPERTIES TIMEOUT ${_pcofm_t120})
  endif()
endforeach()
