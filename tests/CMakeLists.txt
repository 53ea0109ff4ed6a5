find_package(GTest REQUIRED)
include(GoogleTest)

# Shared helpers (generated test shapes etc.).
file(GLOB PCOFM_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(pcofm_test_support STATIC ${PCOFM_TEST_SUPPORT})
target_include_directories(pcofm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcofm_test_support PUBLIC pcofm pcofm_tools GTest::gtest pcofm_warnings)

# One executable per *_test.cpp; each test case is a ctest test.
file(GLOB PCOFM_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp
  ${PROJECT_SOURCE_DIR}/manifolds/tests/*_test.cpp)
foreach(src ${PCOFM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pcofm_test_support GTest::gtest_main GTest::gmock pcofm_warnings
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    PCOFM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PCOFM_CLI="$<TARGET_FILE:pcofm_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT ${_pcofm_t60} PROPERTIES TIMEOUT ${_pcofm_t300})
endforeach()

# The installed CMake package, used by an outside project (tests/install_consumer).
add_test(NAME InstallConsumer
  COMMAND ${CMAKE_COMMAND} -DREPO_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run_test.cmake)
set_tests_properties(InstallConsumer PROPERTIES TIMEOUT ${_pcofm_t300})
