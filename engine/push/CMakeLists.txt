add_library(pushtamp_push
  push_config.cpp
  push_executor.cpp
)
target_link_libraries(pushtamp_push PUBLIC pushtamp_motion pushtamp_perception pushtamp_execute)
