# teleoperation of the physical panda (engine/execute): joint and tool jogs, gripper, friction grasp and release, manual pushes
add_library(pushtamp_teleop snapshot.cpp teleop.cpp teleop_script.cpp)
target_link_libraries(pushtamp_teleop PUBLIC pushtamp_push pushtamp_execute pushtamp_sim pushtamp_robot)
