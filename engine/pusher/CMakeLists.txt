# the pusher: its mdp over engine/push and the tamp solver's verdict (PushEnv, an rl::Env), the
# pusher interface with the learned, random and heuristic pushers, and the stepped episode.
# libtorch stays inside engine/rl (the learned pusher uses rl::Policy).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(pushtamp_pusher
  dataset_progress.cpp
  evaluation.cpp
  heuristic_pusher.cpp
  learned_pusher.cpp
  push_env.cpp
  push_env_config.cpp
  push_episode.cpp
  push_oracle.cpp
  training.cpp
  pusher.cpp
  random_pusher.cpp
  scene_dataset.cpp
  start_sampler.cpp
)
target_link_libraries(pushtamp_pusher
  PUBLIC pushtamp_push pushtamp_tamp pushtamp_rl pushtamp_distributed pushtamp_render pushtamp_perception pushtamp_plot opencv_core
  PRIVATE opencv_imgproc)
target_include_directories(pushtamp_pusher SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
