# ros 1 (debian's roscpp, message headers, tf2): the bridge that runs the hybrid planner on a robot
# and the simulated robot and camera behind the same topics. ros types stay in this module and
# app/pushtamp-ros*. without ros (scripts/setup installs it) nothing here is built and tests/ros
# fails loudly.
find_package(PkgConfig REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core)
pkg_check_modules(PUSHTAMP_ROS IMPORTED_TARGET roscpp tf2_ros)
find_path(PUSHTAMP_ROS_MSGS_INCLUDE sensor_msgs/Image.h)
find_path(PUSHTAMP_ROS_TRAJECTORY_INCLUDE trajectory_msgs/JointTrajectory.h)
find_path(PUSHTAMP_ROS_MARKERS_INCLUDE visualization_msgs/MarkerArray.h)
if(NOT PUSHTAMP_ROS_FOUND OR NOT PUSHTAMP_ROS_MSGS_INCLUDE OR NOT PUSHTAMP_ROS_TRAJECTORY_INCLUDE OR NOT PUSHTAMP_ROS_MARKERS_INCLUDE)
  message(WARNING "ros 1 not found (roscpp, tf2_ros, sensor_msgs, trajectory_msgs, visualization_msgs): "
                  "pushtamp-ros and pushtamp-ros-sim are not built and the ros tests fail; run scripts/setup")
  set(PUSHTAMP_HAVE_ROS OFF CACHE INTERNAL "")
  return()
endif()
set(PUSHTAMP_HAVE_ROS ON CACHE INTERNAL "")
# debian's ros 1 message headers do not compile as c++20 (they rebind std::allocator<void>): the
# one file that includes them is built as c++17 behind plain types (ros_io.h)
add_library(pushtamp_ros_io ros_io.cpp ros_config.cpp gripper_goal.cpp)
set_target_properties(pushtamp_ros_io PROPERTIES CXX_STANDARD 17)
target_link_libraries(pushtamp_ros_io PUBLIC pushtamp_common ${OpenCV_LIBS} PRIVATE PkgConfig::PUSHTAMP_ROS)
target_include_directories(pushtamp_ros_io SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
add_library(pushtamp_ros bridge.cpp ros_convert.cpp sim_robot.cpp)
target_link_libraries(pushtamp_ros PUBLIC pushtamp_hybrid pushtamp_ros_io)
