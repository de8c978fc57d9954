#include "engine/rl/config.h"

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"

namespace pushtamp::rl {
namespace {

using nlohmann::json;

std::string ErrorOf(const json& j) {
  try {
    ParseTrainConfig(j, "test.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RlConfig, ShippedConfigsLoad) {
  const TrainConfig c = LoadTrainConfig(AssetPath("config/rl/cartpole_ppo.json").string());
  EXPECT_EQ(c.env_name, "cartpole");
  EXPECT_EQ(c.policy.type, "mlp");
  EXPECT_EQ(c.ppo.total_steps, 200000);
  EXPECT_EQ(c.solve.threshold, 475.0);
  const TrainConfig g = LoadTrainConfig(AssetPath("config/rl/gridpush_ppo.json").string());
  EXPECT_EQ(g.env_name, "gridpush");
  EXPECT_EQ(g.policy.type, "cnn");
  EXPECT_EQ(g.policy.convs.size(), 3U);
  EXPECT_EQ(g.solve.metric, "success");
  const TrainConfig p = LoadTrainConfig(AssetPath("config/rl/pusher_cnn_ppo.json").string());
  EXPECT_EQ(p.policy.convs.size(), 3U);
  EXPECT_EQ(p.env_params.at("cell_px").get<int>() * p.env_params.at("rows").get<int>(), 100);
}

TEST(RlConfig, ErrorsNameTheFileAndField) {
  EXPECT_NE(ErrorOf({{"ppo", {{"num_envz", 3}}}}).find("test.json: field 'ppo.num_envz': unknown field"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"ppo", {{"num_envs", 0}}}}).find("'ppo.num_envs'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"ppo", {{"learning_rate", -1.0}}}}).find("'ppo.learning_rate': must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"policy", {{"type", "rnn"}}}}).find("'policy.type'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"env", {{"name", "atari"}}}}).find("unknown environment 'atari'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"env", {{"name", "gridpush"}, {"rows", 1}}}}).find("'env.rows'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"ppo", {{"num_envs", 3}, {"num_steps", 5}, {"num_minibatches", 4}}}}).find("num_minibatches"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"policy", {{"convs", {{{"kernel", 3}, {"strde", 1}}}}}}}).find("'policy.convs[0].strde'"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(json::object()), "");  // every field has a default
}

}  // namespace
}  // namespace pushtamp::rl
