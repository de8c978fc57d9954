// the exported policy as a torchscript module (engine/rl/torch/script_export.cpp): its own forward
// gives the c++ policy's logits and values, the policy rebuilt from it is the same policy, and an
// export of the parameters alone (the format before) still loads and is rewritten exactly
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/rl/export_check.h"
#include "engine/rl/ppo.h"
#include "tests/support/test_support.h"

namespace pushtamp::rl {
namespace {

namespace fs = std::filesystem;

fs::path ExportDir(const std::string& name) {
  const fs::path d = ::pushtamp::testing_support::TestTempDir() / ("pushtamp_export_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// a small cnn of the pusher's kind: two heads over a 1 x 20 x 20 image
PolicyConfig SmallCnn() {
  PolicyConfig c;
  c.type = "cnn";
  c.activation = "relu";
  c.convs = {{8, 4, 2}, {8, 3, 1}};
  c.cnn_hidden = 32;
  return c;
}

// the written file, run by torch's interpreter, against the policy in memory
void ExpectScriptedMatches(const Policy& p, const fs::path& file) {
  const std::vector<float> obs = RandomObservations(p.obs_spec(), 8, 7);
  const ExportCheck c = CheckExport(p, file, obs, 8);
  EXPECT_EQ(c.observations, 8);
  EXPECT_LE(c.max_logit_diff_scripted, 1e-6);
  EXPECT_LE(c.max_value_diff_scripted, 1e-6);
  EXPECT_EQ(c.max_logit_diff_reloaded, 0.0);
  EXPECT_EQ(c.max_value_diff_reloaded, 0.0);
  EXPECT_EQ(c.greedy_actions_differing, 0);
  EXPECT_TRUE(c.Passed(1e-5));
  // and the comparison is not of constants: the value differs between observations
  const PolicyOutputs out = p.forward(obs.data(), 8);
  EXPECT_NE(out.values[0], out.values[1]);
}

TEST(ScriptedExport, ACnnsForwardGivesThePolicysLogitsAndValue) {
  const fs::path dir = ExportDir("cnn");
  const Policy p(SmallCnn(), {{1, 20, 20}}, {{3, 5}}, 3);
  ExportPolicyWeights(p, dir / "policy.pt");
  ExpectScriptedMatches(p, dir / "policy.pt");
  // forward returns one logits tensor per head, then the value
  const std::vector<float> obs = RandomObservations(p.obs_spec(), 2, 1);
  const PolicyOutputs out = RunExportedForward(dir / "policy.pt", obs.data(), 2, 400);
  EXPECT_EQ(out.nvec, (std::vector<int>{3, 5}));
  EXPECT_EQ(out.logits.size(), 16U);
  EXPECT_EQ(out.values.size(), 2U);
}

TEST(ScriptedExport, MlpsWithSharedAndSeparateTrunksToo) {
  const fs::path dir = ExportDir("mlp");
  PolicyConfig separate;
  separate.mlp_hidden = {16, 8};
  separate.activation = "tanh";
  const Policy a(separate, {{6}}, {{4, 2, 3}}, 5);
  ExportPolicyWeights(a, dir / "separate.pt");
  ExpectScriptedMatches(a, dir / "separate.pt");
  PolicyConfig shared = separate;
  shared.shared_trunk = true;
  shared.activation = "relu";
  const Policy b(shared, {{6}}, {{2}}, 6);
  ExportPolicyWeights(b, dir / "shared.pt");
  ExpectScriptedMatches(b, dir / "shared.pt");
}

TEST(ScriptedExport, TheParametersKeepTheirNamesAndValues) {
  const fs::path dir = ExportDir("names");
  const Policy p(SmallCnn(), {{1, 20, 20}}, {{3, 5}}, 3);
  ExportPolicyWeights(p, dir / "policy.pt");
  std::string architecture;
  std::vector<std::string> names;
  std::vector<float> flat;
  for (const NamedTensor& t : LoadExportedWeights(dir / "policy.pt", &architecture)) {
    names.push_back(t.name);
    flat.insert(flat.end(), t.values.begin(), t.values.end());
  }
  EXPECT_EQ(architecture, p.describe());
  EXPECT_EQ(names, (std::vector<std::string>{"trunk.0.weight", "trunk.0.bias", "trunk.2.weight", "trunk.2.bias",
                                             "trunk.5.weight", "trunk.5.bias", "pi.0.weight", "pi.0.bias",
                                             "pi.1.weight", "pi.1.bias", "v.weight", "v.bias"}));
  EXPECT_EQ(flat, p.flat_parameters());
}

// tests/rl/data/parameters-only-cartpole.pt: what ExportPolicyWeights wrote before the scripted
// format (pushtamp rl-selftest --env cartpole --steps 1024 at acef25d): parameters and the
// architecture, no forward
TEST(ScriptedExport, AParametersOnlyExportLoadsAndIsRewrittenExactly) {
  const fs::path old_file = fs::path(PUSHTAMP_TEST_DATA_DIR) / "data" / "parameters-only-cartpole.pt";
  const std::unique_ptr<Policy> before = LoadExportedPolicy(old_file);
  EXPECT_EQ(before->obs_spec().shape, (std::vector<int64_t>{4}));
  const std::vector<float> obs = RandomObservations(before->obs_spec(), 16, 11);
  // it has no forward to run
  const std::string error = ::pushtamp::testing_support::ErrorOf([&] { RunExportedForward(old_file, obs.data(), 16, 4); });
  EXPECT_NE(error.find("parameters-only-cartpole.pt"), std::string::npos) << error;
  EXPECT_NE(error.find("no forward"), std::string::npos) << error;
  const fs::path dir = ExportDir("rewrite");
  ExportPolicyWeights(*before, dir / "policy.pt");
  ExpectScriptedMatches(*before, dir / "policy.pt");
  // the same numbers before and after the rewrite, bit for bit
  const std::unique_ptr<Policy> after = LoadExportedPolicy(dir / "policy.pt");
  const PolicyOutputs a = before->forward(obs.data(), 16), b = after->forward(obs.data(), 16);
  EXPECT_EQ(a.logits, b.logits);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(after->flat_parameters(), before->flat_parameters());
  std::mt19937_64 rng_a(1), rng_b(1);
  std::vector<int> act_a(16), act_b(16);
  before->act(obs.data(), nullptr, 16, rng_a, false, act_a.data(), nullptr, nullptr);
  after->act(obs.data(), nullptr, 16, rng_b, false, act_b.data(), nullptr, nullptr);
  EXPECT_EQ(act_a, act_b);
}

TEST(ScriptedExport, AFileThatIsNoTorchscriptIsRefusedNamingIt) {
  const fs::path dir = ExportDir("bad");
  const fs::path bad = dir / "policy.pt";
  std::ofstream(bad) << "not a zip archive";
  const float obs[4] = {0, 0, 0, 0};
  const std::string error = ::pushtamp::testing_support::ErrorOf([&] { RunExportedForward(bad, obs, 1, 4); });
  EXPECT_NE(error.find(bad.string()), std::string::npos) << error;
  EXPECT_NE(error.find("not a torchscript archive"), std::string::npos) << error;
}

}  // namespace
}  // namespace pushtamp::rl
