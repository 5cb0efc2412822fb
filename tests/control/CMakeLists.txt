if(TARGET quadctl::urdf)
  quadctl_add_test(test_controller test_controller.cpp test_config.cpp test_controller_fuzz.cpp test_divergence.cpp
    test_disturbance_observer.cpp
    LIBS quadctl::urdf)
  target_include_directories(test_controller PRIVATE ${PROJECT_SOURCE_DIR}/bench)
  # Pipeline: LowState -> estimation -> Controller -> LowCommand (control/pipeline.hpp).
  quadctl_add_test(test_pipeline test_pipeline.cpp
    LIBS quadctl::urdf)
endif()
