#pragma once

// a small pusher training config (a narrow cnn, short rollouts) for tests that train. the rewards
// come from the counted tolerance tau_work (docs/pusher.md); tau_s is only the wall-clock cap on
// each solve, 30 s here (the default is 20 s) so that even a very busy machine (ctest -j, other
// jobs) cannot reach it and change the rewards that tests compare run against run
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pushtamp::testing_support {

inline nlohmann::json TinyPusherTrainConfig(const std::vector<std::string>& datasets, int num_envs, int num_steps,
                                            int total_steps) {
  return {{"seed", 3},
          {"env_threads", 2},
          {"torch_threads", 1},
          {"env", {{"name", "push"}, {"datasets", datasets}, {"tau_s", 30.0}, {"max_pushes", 3}}},
          {"policy",
           {{"type", "cnn"},
            {"activation", "relu"},
            {"convs", {{{"out_channels", 4}, {"kernel", 8}, {"stride", 4}}, {{"out_channels", 4}, {"kernel", 4}, {"stride", 2}},
                       {{"out_channels", 4}, {"kernel", 3}, {"stride", 1}}}},
            {"cnn_hidden", 32}}},
          {"ppo",
           {{"num_envs", num_envs}, {"num_steps", num_steps}, {"total_steps", total_steps}, {"learning_rate", 0.001},
            {"num_minibatches", 2}, {"update_epochs", 2}, {"ent_coef", 0.01}}},
          {"solve", {{"metric", "success"}, {"threshold", 0.9}, {"window", 10}, {"stop_when_solved", false}}}};
}

}  // namespace pushtamp::testing_support
