# Simulation tests (Simbody).  Added by tests/CMakeLists.txt only when
# Simbody and quadctl::urdf are found and the Simbody demo is built.
#
# 1. test_sim_harness (doctest): the harness itself.
# 2. One CTest per scenario: quadctl_sim --no-plots into the build dir; the
#    program exits 0 only if metrics.json has pass = true, i.e. no fall and
#    every target of issue 6 met (thresholds in scenarios.hpp, not loosened
#    here).  A fall always fails (exit code 1).
quadctl_add_test(test_sim_harness test_sim_harness.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/test_main.cpp
  LIBS quadctl::urdf SIMBODY)
target_include_directories(test_sim_harness PRIVATE ${PROJECT_SOURCE_DIR}/simbody_demo/include)

set(_out ${CMAKE_CURRENT_BINARY_DIR})
# The fall detector must catch a collapsing robot: the run has to fail.
add_test(NAME sim_fall_is_a_failure
  COMMAND quadctl_sim --scenario stand --controller limp --no-plots --out ${_out}/limp)
set_tests_properties(sim_fall_is_a_failure PROPERTIES WILL_FAIL TRUE TIMEOUT 120 LABELS sim)

add_test(NAME sim_stand_fallback
  COMMAND quadctl_sim --scenario stand --controller stand --no-plots --out ${_out}/stand)
set_tests_properties(sim_stand_fallback PROPERTIES TIMEOUT 120 LABELS sim)

# The paper's experiments, with quadctl's Controller (only when it is built in).
if(EXISTS ${PROJECT_SOURCE_DIR}/include/quadctl/control/controller.hpp
   AND EXISTS ${PROJECT_SOURCE_DIR}/simbody_demo/include/quadctl_sim/quadctl_controller.hpp)
  foreach(sc twist turn gaits push)
    add_test(NAME sim_${sc}
      COMMAND quadctl_sim --scenario ${sc} --controller quadctl --no-plots --log-every 5 --out ${_out}/${sc})
    set_tests_properties(sim_${sc} PROPERTIES TIMEOUT 300 LABELS sim)
  endforeach()
endif()
