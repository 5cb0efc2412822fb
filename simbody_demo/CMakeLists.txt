# quadctl_sim: the paper's Sect. 4 experiments on a simulated A1 (Simbody).
find_package(Simbody 3.7 QUIET)
if(NOT Simbody_FOUND)
  message(STATUS "quadctl: Simbody not found, quadctl_sim not built")
  return()
endif()
if(NOT TARGET quadctl::urdf)
  message(STATUS "quadctl: urdfdom not found, quadctl_sim not built")
  return()
endif()

add_executable(quadctl_sim quadctl_sim.cpp)
target_include_directories(quadctl_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadctl_sim PRIVATE quadctl::urdf SimTKsimbody SimTKmath SimTKcommon)
# Debian's SimTK is built without NDEBUG and changes class layout with it:
# every translation unit including Simbody must be compiled with -UNDEBUG.
target_compile_options(quadctl_sim PRIVATE ${QUADCTL_WARNINGS} -UNDEBUG)
target_compile_definitions(quadctl_sim PRIVATE
  QUADCTL_SIM_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot.py")

# The real controller (quadctl::Controller) when its header exists; the
# fallback StandController is always built in.
option(QUADCTL_SIM_WITH_CONTROLLER "Drive quadctl_sim with quadctl's Controller" ON)
if(QUADCTL_SIM_WITH_CONTROLLER AND EXISTS ${PROJECT_SOURCE_DIR}/include/quadctl/control/controller.hpp
   AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include/quadctl_sim/quadctl_controller.hpp)
  target_compile_definitions(quadctl_sim PRIVATE QUADCTL_SIM_HAVE_CONTROLLER)
  target_sources(quadctl_sim PRIVATE a1_stack.cpp)
  message(STATUS "quadctl_sim: using quadctl::Controller")
else()
  message(STATUS "quadctl_sim: quadctl::Controller not available, fallback stand controller only")
endif()
