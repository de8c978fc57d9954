# ppo with mlp and cnn policies. libtorch is confined to policy.cpp and ppo.cpp (and linked
# privately); the environments, rollout buffer and trainer compile without it.
find_package(Torch REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(pushtamp_rl
  cartpole.cpp
  config.cpp
  gridpush.cpp
  metrics.cpp
  policy.cpp
  ppo.cpp
  rollout.cpp
  selftest.cpp
  trainer.cpp
  vec_env.cpp
)
target_link_libraries(pushtamp_rl
  PUBLIC pushtamp_common nlohmann_json::nlohmann_json
  PRIVATE ${TORCH_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
target_include_directories(pushtamp_rl SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# the torch target carries TORCH_CXX_FLAGS (-D_GLIBCXX_USE_CXX11_ABI=1, gcc's default) as an
# interface option, so it reaches this target through the private link
