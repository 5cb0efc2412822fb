quadctl_add_test(test_dynamics test_dynamics.cpp test_centroidal.cpp)
if(Simbody_FOUND AND TARGET quadctl::urdf AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_simbody.cpp)
  quadctl_add_test(test_dynamics_simbody test_simbody.cpp
    LIBS quadctl::urdf SIMBODY)
  target_include_directories(test_dynamics_simbody PRIVATE ${PROJECT_SOURCE_DIR}/simbody_demo/include)
endif()
