# API examples, each run as a test on a small generated shape.
foreach(example swap_constraints compare_solvers embed)
  add_executable(example_${example} ${CMAKE_CURRENT_SOURCE_DIR}/${example}/main.cpp)
  target_link_libraries(example_${example} PRIVATE pcofm pcofm_tools pcofm_warnings)
  if(PCOFM_BUILD_TESTS)
    add_test(NAME example.${example} COMMAND example_${example})
    set_tests_properties(example.${example} PROPERTIES TIMEOUT ${_pcofm_t120})
  endif()
endforeach()
