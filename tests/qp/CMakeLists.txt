quadctl_add_test(test_qp test_qp.cpp test_qp_random.cpp test_qp_unbounded.cpp)
