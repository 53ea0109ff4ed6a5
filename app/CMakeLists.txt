# The `pcofm` program (docs/cli.md): one cmd_*.cpp per command, registered by
# PCOFM_REGISTER_COMMAND (command.h).
file(GLOB PCOFM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pcofm_cli ${PCOFM_CLI_SOURCES})
set_target_properties(pcofm_cli PROPERTIES OUTPUT_NAME pcofm)
target_link_libraries(pcofm_cli PRIVATE pcofm pcofm_tools pcofm_warnings glog::glog
                      nlohmann_json::nlohmann_json Threads::Threads)
