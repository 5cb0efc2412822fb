quadctl_add_test(test_planner
  test_swing.cpp
  test_gait.cpp
  test_body_reference.cpp
  test_foothold.cpp
  test_contact_force.cpp
  test_closed_loop.cpp
  test_planner_heap.cpp
  test_legs.cpp
  test_gait_legs.cpp)
# Debug + sanitizers at -O0 makes the closed-loop and 10^6-step tests take
# minutes; -O1 keeps asserts, ASan and UBSan and runs them in seconds.
if(QUADCTL_SANITIZE)
  target_compile_options(test_planner PRIVATE -O1)
endif()
