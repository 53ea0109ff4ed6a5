# An outside project that uses an installed pcofm, as a user would:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/pcofm/is/installed
# Built and run by the InstallConsumer test (run_test.cmake).
cmake_minimum_required(VERSION 3.18)
project(pcofm_consumer LANGUAGES CXX)

find_package(pcofm 0.1 REQUIRED)
message(STATUS "pcofm ${pcofm_VERSION} from ${pcofm_DIR}")

add_executable(consumer main.cpp)
# pcofm::pcofm brings the include paths (manifolds too), C++17 and the dependencies.
target_link_libraries(consumer PRIVATE pcofm::pcofm pcofm::tools)
