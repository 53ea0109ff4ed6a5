file(GLOB PCOFM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcofm ${PCOFM_SOURCES})
add_library(pcofm::pcofm ALIAS pcofm)
target_include_directories(pcofm PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(pcofm
  PUBLIC pcofm_manifolds Eigen3::Eigen Ceres::ceres
  PRIVATE pcofm_warnings Spectra::Spectra CGAL::CGAL glog::glog nanoflann::nanoflann nlohmann_json::nlohmann_json
          LibLZMA::LibLZMA pcofm_cholmod Threads::Threads)
# CGAL is header-only here; keep its assertions out of Release builds.
target_compile_definitions(pcofm PRIVATE $<$<CONFIG:Release>:CGAL_NDEBUG>)
