#include "engine/pusher/learned_pusher.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/pusher/push_oracle.h"
#include "engine/rl/policy.h"
#include "engine/rl/export_check.h"
#include "engine/rl/ppo.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::pusher {
namespace {

namespace fs = std::filesystem;

rl::PolicyConfig SmallCnn() {
  rl::PolicyConfig c;
  c.type = "cnn";
  c.activation = "relu";
  c.convs = {{4, 8, 4}, {4, 4, 2}, {4, 3, 1}};
  c.cnn_hidden = 16;
  return c;
}

fs::path Export(const std::string& name, const rl::ObsSpec& obs, const rl::ActionSpec& actions) {
  const fs::path p = testing_support::ProcessTempDir("pushtamp_learned_test_") / name;
  rl::Policy policy(SmallCnn(), obs, actions, 5);
  rl::ExportPolicyWeights(policy, p);
  return p;
}

cv::Mat SomeObjects() {
  cv::Mat m(100, 100, CV_8U, cv::Scalar(0));
  m(cv::Rect(30, 40, 20, 14)).setTo(1);
  m(cv::Rect(55, 40, 20, 14)).setTo(1);
  return m;
}

TEST(LearnedPusher, ProposalsAreTheMostLikelyCombinationsOfTheFourHeads) {
  const fs::path p = Export("ok.pt", {{1, 100, 100}}, {{21, 31, 21, 31}});
  LearnedPusher pusher(p.string(), PusherGeometry::Default(), false);
  const cv::Mat objects = SomeObjects();
  const std::vector<PushProposal> top = pusher.Propose(objects, 5);
  ASSERT_EQ(top.size(), 5u);
  // the product of the heads' probabilities, as the policy gives them
  std::vector<float> in(10000);
  ObjectsToFloats(objects, in.data());
  const std::vector<float> probs = pusher.policy().probabilities(in.data(), nullptr);
  auto prob = [&](const push::PushAction& a) {
    return static_cast<double>(probs[a.sx]) * probs[21 + a.sy] * probs[52 + a.ex] * probs[73 + a.ey];
  };
  for (size_t i = 0; i < top.size(); ++i) {
    EXPECT_NEAR(top[i].probability, prob(top[i].action), 1e-12);
    if (i > 0) {
      EXPECT_GE(top[i - 1].probability, top[i].probability);
    }
  }
  // no other combination beats the first
  int best[4];
  size_t offset = 0;
  const int nvec[4] = {21, 31, 21, 31};
  for (int d = 0; d < 4; ++d) {
    best[d] = static_cast<int>(std::max_element(probs.begin() + offset, probs.begin() + offset + nvec[d]) - probs.begin() - offset);
    offset += nvec[d];
  }
  EXPECT_EQ(top[0].action, (push::PushAction{best[0], best[1], best[2], best[3]}));
  // greedy choice = the best proposal; with it avoided, the second
  std::mt19937_64 rng(1);
  EXPECT_EQ(pusher.Choose(objects, rng), top[0].action);
  EXPECT_EQ(pusher.Choose(objects, rng, {top[0].action}), top[1].action);
}

TEST(LearnedPusher, PolicyOfAnotherShapeIsRefusedNamingTheFile) {
  const fs::path obs = Export("obs.pt", {{1, 50, 50}}, {{21, 31, 21, 31}});
  try {
    LearnedPusher(obs.string(), PusherGeometry::Default(), false);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(obs.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1 x 50 x 50"), std::string::npos) << e.what();
  }
  const fs::path act = Export("act.pt", {{1, 100, 100}}, {{21, 31, 21}});
  EXPECT_THROW(LearnedPusher(act.string(), PusherGeometry::Default(), false), Error);
}

TEST(LearnedPusher, MissingOrNonPolicyFileIsAClearError) {
  EXPECT_THROW(LearnedPusher("/nonexistent/policy.pt", PusherGeometry::Default(), false), Error);
  const fs::path junk = testing_support::ProcessTempDir("pushtamp_learned_test_") / "junk.pt";
  { std::ofstream(junk) << "not a torchscript archive"; }
  try {
    LearnedPusher(junk.string(), PusherGeometry::Default(), false);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(junk.string()), std::string::npos) << e.what();
  }
}

TEST(MakePusher, UnknownKindNamesTheKinds) {
  PusherOptions o;
  o.kind = "clever";
  try {
    MakePusher(o, PusherGeometry::Default());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("heuristic"), std::string::npos);
  }
}

// the shipped model was re-exported as a torchscript module: its own forward (what python's
// torch.jit.load runs) gives the learned pusher's policy's logits, on the pusher's observation
TEST(LearnedPusher, TheShippedModelsForwardIsItsPolicys) {
  LearnedPusher pusher(DefaultPolicyPath(), PusherGeometry::Default(), false);
  std::vector<float> obs(3 * 10000);
  ObjectsToFloats(SomeObjects(), obs.data());
  const std::vector<float> random = rl::RandomObservations(pusher.policy().obs_spec(), 2, 3);
  std::copy(random.begin(), random.end(), obs.begin() + 10000);
  const rl::ExportCheck c = rl::CheckExport(pusher.policy(), DefaultPolicyPath(), obs, 3);
  EXPECT_TRUE(c.Passed(1e-5)) << c.max_logit_diff_scripted << " " << c.max_value_diff_scripted;
  // and the first proposal is every head's argmax (the file's too: CheckExport compared them)
  const rl::PolicyOutputs out = pusher.policy().forward(obs.data(), 1);
  const std::vector<int> greedy = rl::GreedyActions(out, 0);
  const push::PushAction first = pusher.Propose(SomeObjects(), 1).at(0).action;
  EXPECT_EQ(greedy, (std::vector<int>{first.sx, first.sy, first.ex, first.ey}));
}

}  // namespace
}  // namespace pushtamp::pusher
