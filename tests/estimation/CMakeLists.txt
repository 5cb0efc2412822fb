quadctl_add_test(test_estimation test_estimation.cpp test_attitude_filter.cpp test_joint_friction.cpp)
if(TARGET quadctl::urdf)
  # Contact and base-state estimation on the A1 (URDF).
  quadctl_add_test(test_state_estimation test_contact_estimator.cpp test_base_state.cpp LIBS quadctl::urdf)
endif()
