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

# quadctl's Controller drives the robot (a1_stack.cpp compiles it once, as
# an object library that tests/sim's test_sim_harness links too); the stand,
# planner-jt and limp controllers are for the harness's own tests.
add_library(quadctl_sim_stack OBJECT a1_stack.cpp)
target_link_libraries(quadctl_sim_stack PUBLIC quadctl::quadctl)
target_compile_options(quadctl_sim_stack PRIVATE ${QUADCTL_WARNINGS} -UNDEBUG)
target_link_libraries(quadctl_sim PRIVATE quadctl_sim_stack)
