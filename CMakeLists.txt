cmake_minimum_required(VERSION 3.16)
project(quadctl VERSION 0.1.0 LANGUAGES CXX)

# quadctl is header-only. Two targets:
#   quadctl::quadctl  the real-time core (Eigen only, no heap in the tick)
#   quadctl::urdf     adds the URDF loader (urdfdom; load time may allocate)

set(QUADCTL_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(QUADCTL_IS_TOP_LEVEL ON)
endif()

option(QUADCTL_BUILD_TESTS "Build the unit tests" ${QUADCTL_IS_TOP_LEVEL})
option(QUADCTL_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ${QUADCTL_IS_TOP_LEVEL})
option(QUADCTL_BUILD_EXAMPLES "Build the examples" ${QUADCTL_IS_TOP_LEVEL})
option(QUADCTL_BUILD_SIMBODY_DEMO "Build the Simbody A1 demo" ${QUADCTL_IS_TOP_LEVEL})
option(QUADCTL_WERROR "Treat warnings as errors" OFF)
option(QUADCTL_SANITIZE "Build tests with -fsanitize=address,undefined" OFF)
option(QUADCTL_FUZZ "Build the libFuzzer URDF target (needs clang)" OFF)
option(QUADCTL_HEADER_CHECK "Compile every header on its own and check the layering" ${QUADCTL_IS_TOP_LEVEL})

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(quadctl INTERFACE)
add_library(quadctl::quadctl ALIAS quadctl)
target_include_directories(quadctl INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(quadctl INTERFACE cxx_std_17)
target_link_libraries(quadctl INTERFACE Eigen3::Eigen)
target_compile_definitions(quadctl INTERFACE
  QUADCTL_MODEL_DIR="$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/models>$<INSTALL_INTERFACE:$<INSTALL_PREFIX>/${CMAKE_INSTALL_DATADIR}/quadctl/models>")

find_package(urdfdom QUIET)
if(urdfdom_FOUND)
  add_library(quadctl_urdf INTERFACE)
  add_library(quadctl::urdf ALIAS quadctl_urdf)
  set_target_properties(quadctl_urdf PROPERTIES EXPORT_NAME urdf)
  target_link_libraries(quadctl_urdf INTERFACE quadctl urdfdom::urdfdom_model)
else()
  message(STATUS "quadctl: urdfdom not found, quadctl::urdf not available")
endif()

if(QUADCTL_IS_TOP_LEVEL)
  set(QUADCTL_WARNINGS -Wall -Wextra)
  if(QUADCTL_WERROR)
    list(APPEND QUADCTL_WARNINGS -Werror)
  endif()
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
  endif()
endif()

if(QUADCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(QUADCTL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(QUADCTL_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(QUADCTL_BUILD_SIMBODY_DEMO)
  add_subdirectory(simbody_demo)
endif()

# ---- install / package -------------------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/quadctl/models)
set(_targets quadctl)
if(TARGET quadctl_urdf)
  list(APPEND _targets quadctl_urdf)
endif()
install(TARGETS ${_targets} EXPORT quadctlTargets)
install(EXPORT quadctlTargets NAMESPACE quadctl::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadctl)
configure_package_config_file(cmake/quadctlConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/quadctlConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadctl)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/quadctlConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/quadctlConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/quadctlConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadctl)
