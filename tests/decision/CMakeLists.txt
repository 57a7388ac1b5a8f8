fdi_add_test(decision_test decision_test.cpp)
