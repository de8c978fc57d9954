pushtamp_add_test(test_robot SOURCES kinematic_tree_test.cpp inverse_kinematics_test.cpp robot_model_test.cpp
  LIBS pushtamp_robot)
