find_package(ompl REQUIRED)
add_library(pushtamp_motion
  motion_config.cpp
  robot_collision_checker.cpp
  trajectory.cpp
  cartesian_path.cpp
  motion_planner.cpp
)
target_include_directories(pushtamp_motion SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(pushtamp_motion PUBLIC pushtamp_sim PRIVATE ${OMPL_LIBRARIES})
