pushtamp_add_test(test_motion SOURCES motion_planner_test.cpp cartesian_path_test.cpp trajectory_test.cpp
  motion_config_test.cpp LIBS pushtamp_motion)
