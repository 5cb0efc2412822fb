quadctl_add_test(test_estimation test_estimation.cpp test_attitude_filter.cpp test_joint_friction.cpp)
if(TARGET quadctl::urdf)
  # Contact and base-state estimation on the A1 (URDF).
  quadctl_add_test(test_state_estimation test_contact_estimator.cpp test_base_state.cpp LIBS quadctl::urdf)
endif()
# The friction identification tests integrate 5 x 5 s of a floating robot by
# forward dynamics: minutes at -O0 under the sanitizers; -O1 keeps asserts,
# ASan and UBSan and runs them in seconds.
if(QUADCTL_SANITIZE)
  set_source_files_properties(test_joint_friction.cpp PROPERTIES COMPILE_OPTIONS -O1 SKIP_UNITY_BUILD_INCLUSION ON)
endif()
