# Header-only ceres::Manifold implementations.
add_library(pcofm_manifolds INTERFACE)
add_library(pcofm::manifolds ALIAS pcofm_manifolds)
target_include_directories(pcofm_manifolds INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(pcofm_manifolds INTERFACE Ceres::ceres Eigen3::Eigen)
