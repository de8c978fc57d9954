# ros 1: message conversions (gtest), the end-to-end run over real topics (roscore, the sim node
# and the bridge) and rviz against the sim (its own xvfb screen, a screenshot). without ros these
# fail, loudly: scripts/setup installs it.
if(PUSHTAMP_HAVE_ROS)
  pushtamp_add_test(test_ros SOURCES ros_convert_test.cpp LIBS pushtamp_ros)
  add_test(NAME ros_end_to_end
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/end_to_end.sh $<TARGET_FILE:pushtamp-ros> $<TARGET_FILE:pushtamp-ros-sim> 240)
  set_tests_properties(ros_end_to_end PROPERTIES TIMEOUT 400 LABELS "ros;heavy")
  # the screen grab for the rviz test (and scripts/ros_demo --screenshot): xlib and our png writer
  find_package(X11 REQUIRED)
  add_executable(x11_screenshot x11_screenshot.cpp)
  target_link_libraries(x11_screenshot PRIVATE pushtamp_common X11::X11)
  add_test(NAME ros_rviz
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rviz.sh $<TARGET_FILE:pushtamp-ros-sim> ${PROJECT_SOURCE_DIR}/assets/ros/pushtamp.rviz $<TARGET_FILE:x11_screenshot>)
  set_tests_properties(ros_rviz PROPERTIES TIMEOUT 180 LABELS "ros")
else()
  add_test(NAME ros_missing COMMAND sh -c "echo 'FAIL: ROS 1 was not found at configure time (ros-core, libroscpp-dev, libtf2-ros-dev, message dev packages): pushtamp-ros and its tests are not built; run scripts/setup' >&2; exit 1")
endif()
