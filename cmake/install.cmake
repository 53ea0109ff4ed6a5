# `cmake --install BUILD --prefix P`: headers, the library, the CLI and
# P/lib/cmake/pcofm/pcofm{Config,ConfigVersion,Targets}.cmake for
# find_package(pcofm). tests/install_consumer builds an outside project against it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PCOFM_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/pcofm" CACHE STRING
    "Where pcofmConfig.cmake is installed, relative to the prefix")

set_target_properties(pcofm_manifolds PROPERTIES EXPORT_NAME manifolds)
set_target_properties(pcofm_tools PROPERTIES EXPORT_NAME tools)
install(TARGETS pcofm pcofm_tools pcofm_manifolds EXPORT pcofmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/ ${PROJECT_SOURCE_DIR}/manifolds/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT pcofmTargets NAMESPACE pcofm:: DESTINATION ${PCOFM_INSTALL_CMAKEDIR})
if(TARGET pcofm_cli)
  install(TARGETS pcofm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

get_target_property(PCOFM_LIBRARY_TYPE pcofm TYPE)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pcofmConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/pcofmConfig.cmake INSTALL_DESTINATION ${PCOFM_INSTALL_CMAKEDIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/pcofmConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/pcofmConfig.cmake
  ${PROJECT_BINARY_DIR}/cmake/pcofmConfigVersion.cmake DESTINATION ${PCOFM_INSTALL_CMAKEDIR})
