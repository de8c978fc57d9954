pushtamp_add_test(test_teleop SOURCES teleop_test.cpp LIBS pushtamp_teleop)
