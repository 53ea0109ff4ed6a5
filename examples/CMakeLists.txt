file(GLOB PCOFM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(pcofm_cli ${PCOFM_CLI_SOURCES})
set_target_properties(pcofm_cli PROPERTIES OUTPUT_NAME pcofm)
target_link_libraries(pcofm_cli PRIVATE pcofm pcofm_warnings glog::glog nlohmann_json::nlohmann_json Threads::Threads)
