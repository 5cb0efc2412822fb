quadctl_add_test(test_wbc_hierarchy test_hierarchy.cpp)
if(TARGET quadctl::urdf)
  quadctl_add_test(test_wbc_physics test_wbc_physics.cpp
    LIBS quadctl::urdf)
endif()
if(Simbody_FOUND AND TARGET quadctl::urdf)
  quadctl_add_test(test_wbc_simbody test_wbc_simbody.cpp
    LIBS quadctl::urdf SIMBODY)
  target_include_directories(test_wbc_simbody PRIVATE ${PROJECT_SOURCE_DIR}/simbody_demo/include)
endif()
if(TARGET quadctl::urdf)
  # A task type from outside the library (examples/joint_limit_task.hpp).
  quadctl_add_test(test_wbc_extra_task test_extra_task.cpp
    LIBS quadctl::urdf)
  target_include_directories(test_wbc_extra_task PRIVATE ${PROJECT_SOURCE_DIR}/examples)
endif()
