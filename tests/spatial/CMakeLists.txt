quadctl_add_test(test_spatial test_spatial.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/test_main.cpp)
