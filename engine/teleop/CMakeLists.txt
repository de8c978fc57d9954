# teleoperation: joint and tool jogs, gripper, grasp and release, manual pushes, in bullet
add_library(pushtamp_teleop teleop.cpp)
target_link_libraries(pushtamp_teleop PUBLIC pushtamp_push pushtamp_sim pushtamp_robot)
