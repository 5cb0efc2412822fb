quadctl_add_test(test_estimation test_estimation.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/test_main.cpp)
