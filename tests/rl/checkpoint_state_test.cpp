#include "engine/rl/checkpoint_state.h"

#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/error.h"

namespace pushtamp::rl {
namespace {

nlohmann::json State() {
  std::mt19937_64 rng(7);
  std::ostringstream r;
  r << rng;
  return {{"rng", r.str()},       {"update", 3},   {"global_step", 300},
          {"solved_step", -1},    {"envs", "{}"},  {"window", {{21.5, 22, false}, {500.0, 500, true}}}};
}

// the error ParseTrainerState gives for the state with one field replaced ("" when it parses)
std::string StateError(const std::string& key, const nlohmann::json& value) {
  nlohmann::json s = State();
  s[key] = value;
  try {
    ParseTrainerState(s.dump());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TrainerState, ReadsWhatTheTrainerWrites) {
  const TrainerState t = ParseTrainerState(State().dump());
  EXPECT_EQ(t.update, 3);
  EXPECT_EQ(t.global_step, 300);
  EXPECT_EQ(t.solved_step, -1);
  EXPECT_EQ(t.envs, "{}");
  ASSERT_EQ(t.window.size(), 2u);
  EXPECT_EQ(t.window[1].length, 500);
  EXPECT_TRUE(t.window[1].success);
  std::mt19937_64 a(7), b;
  std::istringstream(t.rng) >> b;
  EXPECT_EQ(a(), b());
}

TEST(TrainerState, CorruptFieldsAreErrorsThatNameThem) {
  EXPECT_NE(StateError("rng", "12 x").find("'rng'"), std::string::npos);
  EXPECT_NE(StateError("rng", 5).find("'rng'"), std::string::npos);
  EXPECT_NE(StateError("update", -1).find("'update'"), std::string::npos);
  EXPECT_NE(StateError("global_step", 1.5).find("'global_step'"), std::string::npos);
  EXPECT_NE(StateError("solved_step", -2).find("'solved_step'"), std::string::npos);
  EXPECT_NE(StateError("envs", nlohmann::json::array()).find("'envs'"), std::string::npos);
  EXPECT_NE(StateError("window", {{1.0, -3, true}}).find("'window'"), std::string::npos);
  EXPECT_NE(StateError("window", {{1.0, 3}}).find("'window'"), std::string::npos);
  EXPECT_NE(StateError("window", "none").find("'window'"), std::string::npos);
  EXPECT_THROW(ParseTrainerState("{\"rng\": "), Error);
  EXPECT_THROW(ParseTrainerState("[1, 2]"), Error);
}

const char* kCnn =
    R"({"activation":"relu","cnn_hidden":512,"convs":[{"kernel":8,"out_channels":32,"stride":4},)"
    R"({"kernel":4,"out_channels":64,"stride":2},{"kernel":3,"out_channels":64,"stride":1}],)"
    R"("nvec":[21,31,21,31],"obs_shape":[1,100,100],"type":"cnn"})";

// the error ParseArchitecture gives for the pusher's network with one field replaced
std::string ArchitectureError(const std::string& key, const nlohmann::json& value) {
  nlohmann::json a = nlohmann::json::parse(kCnn);
  a[key] = value;
  try {
    ParseArchitecture(a.dump());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PolicyArchitecture, ReadsThePushersNetwork) {
  const PolicyArchitecture a = ParseArchitecture(kCnn);
  EXPECT_EQ(a.config.type, "cnn");
  ASSERT_EQ(a.config.convs.size(), 3u);
  EXPECT_EQ(a.config.convs[0].kernel, 8);
  EXPECT_EQ(a.config.convs[2].out_channels, 64);
  EXPECT_EQ(a.config.cnn_hidden, 512);
  EXPECT_EQ(a.obs.shape, (std::vector<int64_t>{1, 100, 100}));
  EXPECT_EQ(a.actions.nvec, (std::vector<int>{21, 31, 21, 31}));
  const PolicyArchitecture m = ParseArchitecture(
      R"({"activation":"tanh","mlp_hidden":[64,64],"nvec":[2],"obs_shape":[4],"shared_trunk":true,"type":"mlp"})");
  EXPECT_EQ(m.config.mlp_hidden, (std::vector<int>{64, 64}));
  EXPECT_TRUE(m.config.shared_trunk);
}

TEST(PolicyArchitecture, SizesThatCannotBeBuiltAreErrors) {
  EXPECT_NE(ArchitectureError("type", "rnn").find("'type'"), std::string::npos);
  EXPECT_NE(ArchitectureError("activation", "gelu").find("'activation'"), std::string::npos);
  EXPECT_NE(ArchitectureError("obs_shape", {1, -100, 100}).find("'obs_shape'"), std::string::npos);
  EXPECT_NE(ArchitectureError("obs_shape", {100, 100}).find("'obs_shape'"), std::string::npos);
  EXPECT_NE(ArchitectureError("obs_shape", {1, 3, 3}).find("kernel"), std::string::npos);
  EXPECT_NE(ArchitectureError("nvec", nlohmann::json::array()).find("'nvec'"), std::string::npos);
  EXPECT_NE(ArchitectureError("nvec", {21, 0}).find("'nvec'"), std::string::npos);
  EXPECT_NE(ArchitectureError("cnn_hidden", 4294967808LL).find("'cnn_hidden'"), std::string::npos);
  EXPECT_NE(ArchitectureError("convs", {{{"kernel", 8}, {"out_channels", 32}}}).find("'stride'"), std::string::npos);
  // each size allowed, together far too many weights
  EXPECT_NE(ArchitectureError("obs_shape", {1, 1000, 1000}).find("weights"), std::string::npos);
  EXPECT_THROW(ParseArchitecture("not json"), Error);
}

}  // namespace
}  // namespace pushtamp::rl
