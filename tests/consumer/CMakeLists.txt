# A downstream project, built twice by the test suite: against an installed
# quadctl (find_package) and with the source tree (add_subdirectory).
cmake_minimum_required(VERSION 3.16)
project(quadctl_consumer LANGUAGES CXX)
option(CONSUMER_USE_SUBDIRECTORY "Use add_subdirectory instead of find_package" OFF)
if(CONSUMER_USE_SUBDIRECTORY)
  add_subdirectory(${QUADCTL_SOURCE_DIR} quadctl)
else()
  find_package(quadctl 0.1 REQUIRED)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE quadctl::quadctl quadctl::urdf)
