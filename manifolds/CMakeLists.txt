# ceres::Manifold implementations (pcofm::manifolds), compiled once here. The
# headers include only ceres/manifold.h and Eigen/Core: inline, the Eigen LU and
# eigensolver bodies cost every including file about 12 s of compile time.
add_library(pcofm_manifolds src/orthogonal_group.cpp)
add_library(pcofm::manifolds ALIAS pcofm_manifolds)
target_compile_features(pcofm_manifolds PUBLIC cxx_std_17)
target_include_directories(pcofm_manifolds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(pcofm_manifolds PUBLIC Ceres::ceres Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:pcofm_warnings> glog::glog)
