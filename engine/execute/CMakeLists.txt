add_library(pushtamp_execute
  execute_config.cpp
  failure.cpp
  joint_profile.cpp
  physical_arm.cpp
  trace.cpp
)
target_link_libraries(pushtamp_execute PUBLIC pushtamp_sim pushtamp_robot pushtamp_common)
