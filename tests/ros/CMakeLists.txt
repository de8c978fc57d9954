# ros 1: message conversions (gtest) and the end-to-end run over real topics (roscore, the sim node
# and the bridge). without ros these fail, loudly: scripts/setup installs it.
if(PUSHTAMP_HAVE_ROS)
  pushtamp_add_test(test_ros SOURCES ros_convert_test.cpp LIBS pushtamp_ros)
  add_test(NAME ros_end_to_end
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/end_to_end.sh $<TARGET_FILE:pushtamp-ros> $<TARGET_FILE:pushtamp-ros-sim> 240)
  set_tests_properties(ros_end_to_end PROPERTIES TIMEOUT 400 LABELS "ros;heavy")
else()
  add_test(NAME ros_missing COMMAND sh -c "echo 'FAIL: ROS 1 was not found at configure time (ros-core, libroscpp-dev, libtf2-ros-dev, message dev packages): pushtamp-ros and its tests are not built; run scripts/setup' >&2; exit 1")
endif()
