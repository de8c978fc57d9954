# ppo with mlp and cnn policies. libtorch lives only in the torch plugin (engine/rl/torch/,
# libpushtamp_rl_torch.so), which pushtamp_rl loads with dlopen the first time a policy is made or
# read: programs that never use a network do not load libtorch at start-up. pushtamp_rl itself
# (environments, rollout buffer, trainer, and the forwarding policy.cpp / ppo.cpp) is torch-free.
find_package(Torch REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

# the plugin: the networks, the ppo update, checkpoints and exports. it compiles the little of
# engine/common it uses itself, so that no static library has to be built position-independent
add_library(pushtamp_rl_torch MODULE
  torch/actor_critic.cpp
  torch/policy_ops.cpp
  torch/ppo_ops.cpp
  torch/script_export.cpp
  ${PROJECT_SOURCE_DIR}/engine/common/error.cpp
)
target_include_directories(pushtamp_rl_torch PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(pushtamp_rl_torch PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(pushtamp_rl_torch PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                                   POSITION_INDEPENDENT_CODE ON)

add_library(pushtamp_rl
  cartpole.cpp
  checkpoint_state.cpp
  config.cpp
  export_check.cpp
  gridpush.cpp
  metrics.cpp
  policy.cpp
  ppo.cpp
  rollout.cpp
  rollout_exchange.cpp
  selftest.cpp
  torch_backend.cpp
  trainer.cpp
  vec_env.cpp
)
target_link_libraries(pushtamp_rl
  PUBLIC pushtamp_common nlohmann_json::nlohmann_json
  PRIVATE pushtamp_distributed
  PRIVATE opencv_core opencv_imgproc Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(pushtamp_rl SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(pushtamp_rl PRIVATE PUSHTAMP_RL_TORCH_PLUGIN="$<TARGET_FILE:pushtamp_rl_torch>")
# whatever links pushtamp_rl can load the plugin, so it is built with it; not in the thread-
# sanitizer build, whose tests make no network (libtorch and its openmp threads are not
# instrumented: tsan would report their synchronisation as races)
if(NOT PUSHTAMP_TSAN)
  add_dependencies(pushtamp_rl pushtamp_rl_torch)
endif()
