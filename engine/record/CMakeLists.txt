# demo recording: a session's actions and states as a ros 1 bag (debian's librosbag, no roscore),
# and its replay. librosbag_storage's headers pull in pluginlib and class_loader (for bag
# encryption plugins) from their own include folders, and the ros 1 message headers build only
# as c++17 (std::allocator<void>::rebind): bag.cpp alone sees them, built as gnu++17.
find_path(ROSBAG_INCLUDE_DIR rosbag/bag.h REQUIRED)
find_path(SENSOR_MSGS_INCLUDE_DIR sensor_msgs/JointState.h REQUIRED)
find_path(PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib REQUIRED)
find_path(CLASS_LOADER_INCLUDE_DIR class_loader/multi_library_class_loader.hpp PATH_SUFFIXES class_loader REQUIRED)
find_path(RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils REQUIRED)
find_path(RCUTILS_INCLUDE_DIR rcutils/shared_library.h PATH_SUFFIXES rcutils REQUIRED)
find_path(AMENT_INDEX_CPP_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp REQUIRED)
find_library(ROSBAG_STORAGE_LIBRARY rosbag_storage REQUIRED)
find_library(ROSCPP_SERIALIZATION_LIBRARY roscpp_serialization REQUIRED)
find_library(ROSTIME_LIBRARY rostime REQUIRED)
find_library(CPP_COMMON_LIBRARY cpp_common REQUIRED)
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
# bag_check.cpp decompresses chunks as librosbag does (both come with librosbag-storage-dev)
find_library(ROSLZ4_LIBRARY roslz4 REQUIRED)
find_package(BZip2 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core)

add_library(pushtamp_record action.cpp action_parse.cpp bag.cpp bag_check.cpp default_actions.cpp recorder.cpp recording.cpp replay.cpp)
set_source_files_properties(bag.cpp PROPERTIES COMPILE_OPTIONS "-std=gnu++17" SKIP_PRECOMPILE_HEADERS ON)
target_include_directories(pushtamp_record SYSTEM PRIVATE
  ${ROSBAG_INCLUDE_DIR} ${SENSOR_MSGS_INCLUDE_DIR} ${PLUGINLIB_INCLUDE_DIR} ${CLASS_LOADER_INCLUDE_DIR}
  ${RCPPUTILS_INCLUDE_DIR} ${RCUTILS_INCLUDE_DIR} ${AMENT_INDEX_CPP_INCLUDE_DIR})
target_link_libraries(pushtamp_record
  PUBLIC pushtamp_teleop pushtamp_tamp pushtamp_push
  PRIVATE ${ROSBAG_STORAGE_LIBRARY} ${ROSCPP_SERIALIZATION_LIBRARY} ${ROSTIME_LIBRARY} ${CPP_COMMON_LIBRARY}
          ${CONSOLE_BRIDGE_LIBRARY} ${ROSLZ4_LIBRARY} BZip2::BZip2 opencv_core)
