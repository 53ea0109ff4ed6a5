# The algorithm library, by subsystem (docs/architecture.md): src/mesh (I/O, validation),
# src/geometry (Laplacian, basis, descriptors, geodesics), src/fmap (the problem, its
# terms and solvers), src/symmetry (the stages of Algorithm 1), with the headers under
# include/pcofm/<same>/. src/tools (generated shapes, the benchmark protocol, reports,
# colours) is not the algorithm: the target pcofm_tools below.
file(GLOB_RECURSE PCOFM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER PCOFM_SOURCES EXCLUDE REGEX "/src/tools/")
add_library(pcofm ${PCOFM_SOURCES})
add_library(pcofm::pcofm ALIAS pcofm)
# Users of the installed package get C++17 from the target (find_package(pcofm)).
target_compile_features(pcofm PUBLIC cxx_std_17)
target_include_directories(pcofm PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Internal headers are named by their folder: #include "mesh/mesh_checks.h".
target_include_directories(pcofm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Header-only and build-only dependencies are wrapped in BUILD_INTERFACE so that
# the installed package (cmake/install.cmake) does not ask consumers for them;
# what a static pcofm links against stays in its link interface, and CHOLMOD
# becomes pcofm::cholmod, defined by pcofmConfig.cmake.
target_link_libraries(pcofm
  PUBLIC pcofm_manifolds Eigen3::Eigen Ceres::ceres
  PRIVATE $<BUILD_INTERFACE:pcofm_warnings> $<BUILD_INTERFACE:Spectra::Spectra> CGAL::CGAL glog::glog
          $<BUILD_INTERFACE:nanoflann::nanoflann> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          LibLZMA::LibLZMA yaml-cpp $<BUILD_INTERFACE:pcofm_cholmod> Threads::Threads)
if(PCOFM_BLAS_LIBRARY)
  target_link_libraries(pcofm PRIVATE ${PCOFM_BLAS_LIBRARY})
endif()
get_target_property(_pcofm_type pcofm TYPE)
if(_pcofm_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(pcofm INTERFACE $<INSTALL_INTERFACE:$<LINK_ONLY:pcofm::cholmod>>)
endif()
if(PCOFM_SANITIZE)
  # A static pcofm built with the sanitizers needs their runtimes wherever it is linked,
  # also in projects that use the installed package.
  target_link_options(pcofm INTERFACE -fsanitize=address,undefined)
  # CGAL 5.5's Eigen_sparse_matrix default constructor leaves m_is_symmetric
  # uninitialised and its swap() (called by Heat_method_3) copies it: UBSan's bool check
  # fires inside CGAL's header. Off for the one file that instantiates it; every other
  # check stays on there.
  set_source_files_properties(src/geometry/geodesics.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=bool)
endif()
# CGAL is header-only here; keep its assertions out of Release builds.
target_compile_definitions(pcofm PRIVATE $<$<CONFIG:Release>:CGAL_NDEBUG>)

# What the tools, tests and examples share but the algorithm does not need: generated
# shapes (CGAL Mesh_3), bending, the benchmark protocol and data layout, reports and
# colours (include/pcofm/tools/). pcofm::tools in the installed package.
file(GLOB PCOFM_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/*.cpp)
# Without the mesher, MakeShape and its kinds throw pcofm::Error naming the option.
if(PCOFM_WITH_MESHER)
  list(FILTER PCOFM_TOOLS_SOURCES EXCLUDE REGEX "/shapes_without_mesher\\.cpp$")
else()
  list(FILTER PCOFM_TOOLS_SOURCES EXCLUDE REGEX "/shapes_mesher\\.cpp$")
endif()
add_library(pcofm_tools ${PCOFM_TOOLS_SOURCES})
add_library(pcofm::tools ALIAS pcofm_tools)
target_include_directories(pcofm_tools PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pcofm_tools
  PUBLIC pcofm
  PRIVATE $<BUILD_INTERFACE:pcofm_warnings> CGAL::CGAL glog::glog
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> Threads::Threads)
target_compile_definitions(pcofm_tools PRIVATE $<$<CONFIG:Release>:CGAL_NDEBUG>)
