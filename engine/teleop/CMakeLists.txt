# teleoperation: joint and tool jogs, gripper, grasp and release, manual pushes, in bullet
add_library(pushtamp_teleop snapshot.cpp teleop.cpp teleop_script.cpp)
target_link_libraries(pushtamp_teleop PUBLIC pushtamp_push pushtamp_sim pushtamp_robot)
