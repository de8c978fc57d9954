#include "engine/rl/policy.h"

#include <dlfcn.h>

#include <cmath>
#include <map>
#include <numeric>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/rl/internal/torch_backend.h"
#include "engine/rl/ppo.h"
#include "tests/support/test_support.h"

namespace pushtamp::rl {
namespace {

PolicyConfig Mlp() {
  PolicyConfig c;
  c.type = "mlp";
  c.mlp_hidden = {16, 16};
  return c;
}

// the logits of an mlp policy's heads for one observation, computed here in double from its
// exported weights (trunk.0, trunk.2, ...: linear and tanh; then pi.k), not by torch
std::vector<std::vector<double>> HandLogits(const Policy& p, const float* obs) {
  const std::filesystem::path file = testing_support::TestTempDir() / "hand_logits_policy.pt";
  ExportPolicyWeights(p, file);
  std::map<std::string, NamedTensor> w;
  for (NamedTensor& t : LoadExportedWeights(file)) w[t.name] = t;
  auto linear = [&](const std::string& name, const std::vector<double>& x) {
    const NamedTensor& W = w.at(name + ".weight");
    const NamedTensor& b = w.at(name + ".bias");
    const size_t rows = static_cast<size_t>(W.shape[0]), cols = static_cast<size_t>(W.shape[1]);
    EXPECT_EQ(cols, x.size()) << name;
    std::vector<double> y(rows);
    for (size_t r = 0; r < rows; ++r) {
      double sum = b.values[r];
      for (size_t c = 0; c < cols; ++c) sum += static_cast<double>(W.values[r * cols + c]) * x[c];
      y[r] = sum;
    }
    return y;
  };
  std::vector<double> x(obs, obs + p.obs_spec().size());
  for (int layer = 0; w.count("trunk." + std::to_string(layer) + ".weight"); layer += 2) {
    x = linear("trunk." + std::to_string(layer), x);
    for (double& v : x) v = std::tanh(v);
  }
  std::vector<std::vector<double>> logits;
  for (size_t k = 0; k < p.action_spec().nvec.size(); ++k) logits.push_back(linear("pi." + std::to_string(k), x));
  return logits;
}

// softmax over the allowed entries (mask null: all)
std::vector<double> Softmax(const std::vector<double>& l, const uint8_t* mask = nullptr) {
  double top = -1e300, sum = 0.0;
  for (size_t i = 0; i < l.size(); ++i) {
    if (!mask || mask[i]) top = std::max(top, l[i]);
  }
  std::vector<double> p(l.size(), 0.0);
  for (size_t i = 0; i < l.size(); ++i) {
    if (!mask || mask[i]) sum += (p[i] = std::exp(l[i] - top));
  }
  for (double& v : p) v /= sum;
  return p;
}

// heads sharp enough that a wrong softmax (uniform, unnormalised, the other head's) shows
PolicyConfig SharpMlp() {
  PolicyConfig c = Mlp();
  c.policy_gain = 1.0;
  return c;
}

TEST(Policy, HeadsAreDistributionsAndLogprobsMatchThem) {
  Policy p(SharpMlp(), {{4}}, {{3, 2}}, 1);
  const float obs[8] = {0.1F, -0.2F, 0.3F, 0.0F, 1.0F, 2.0F, -1.0F, 0.5F};
  std::mt19937_64 rng(3);
  int actions[4];
  float logp[2], values[2];
  p.act(obs, nullptr, 2, rng, false, actions, logp, values);
  for (int i = 0; i < 2; ++i) {
    const std::vector<float> probs = p.probabilities(obs + 4 * i, nullptr);
    ASSERT_EQ(probs.size(), 5U);
    // each head is the softmax of its own logits, computed here from the weights
    const std::vector<std::vector<double>> logits = HandLogits(p, obs + 4 * i);
    const std::vector<double> first = Softmax(logits[0]), second = Softmax(logits[1]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(probs[k], first[k], 1e-6) << "head 0 choice " << k;
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(probs[3 + k], second[k], 1e-6) << "head 1 choice " << k;
    EXPECT_GT(std::abs(first[0] - 1.0 / 3) + std::abs(first[1] - 1.0 / 3), 0.01);  // not near uniform
    ASSERT_GE(actions[2 * i], 0);
    ASSERT_LT(actions[2 * i], 3);
    ASSERT_GE(actions[2 * i + 1], 0);
    ASSERT_LT(actions[2 * i + 1], 2);
    EXPECT_NEAR(logp[i], std::log(probs[actions[2 * i]]) + std::log(probs[3 + actions[2 * i + 1]]), 1e-5);
    EXPECT_TRUE(std::isfinite(values[i]));
    float v = 0;
    p.values(obs + 4 * i, 1, &v);
    EXPECT_EQ(v, values[i]);
  }
}

TEST(Policy, OrthogonalInitStartsNearUniform) {
  // policy heads are initialised with gain 0.01, so the first distributions are almost uniform
  Policy p(Mlp(), {{4}}, {{4}}, 2);
  const float obs[4] = {1.0F, -1.0F, 0.5F, 2.0F};
  for (float q : p.probabilities(obs, nullptr)) EXPECT_NEAR(q, 0.25F, 0.01F);
}

TEST(Policy, MaskedChoicesAreNeverSampled) {
  Policy p(Mlp(), {{4}}, {{5}}, 3);
  const float obs[4] = {0, 0, 0, 0};
  const uint8_t mask[5] = {0, 1, 0, 1, 0};
  const std::vector<float> probs = p.probabilities(obs, mask);
  EXPECT_EQ(probs[0], 0.0F);
  EXPECT_EQ(probs[2], 0.0F);
  EXPECT_EQ(probs[4], 0.0F);
  // the allowed two share the head's softmax over them alone, computed here from the weights
  // (for an observation that makes them differ: with zeros every logit is 0)
  const float seen[4] = {1.0F, -1.0F, 0.5F, 2.0F};
  const std::vector<float> seen_probs = p.probabilities(seen, mask);
  const std::vector<double> expected = Softmax(HandLogits(p, seen)[0], mask);
  ASSERT_GT(std::abs(expected[1] - 0.5), 1e-4);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(seen_probs[k], expected[k], 1e-6) << "choice " << k;
  std::mt19937_64 rng(0);
  int counts[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 2000; ++i) {
    int a = -1;
    float lp = 0;
    p.act(obs, mask, 1, rng, false, &a, &lp, nullptr);
    ++counts[a];
  }
  EXPECT_EQ(counts[0] + counts[2] + counts[4], 0);
  EXPECT_GT(counts[1], 800);
  EXPECT_GT(counts[3], 800);
}

TEST(Policy, GreedyTakesTheMostLikelyChoice) {
  Policy p(Mlp(), {{4}}, {{6, 3}}, 4);
  const float obs[4] = {3.0F, -2.0F, 1.0F, 0.5F};
  const std::vector<float> probs = p.probabilities(obs, nullptr);
  std::mt19937_64 rng(0);
  int a[2];
  p.act(obs, nullptr, 1, rng, true, a, nullptr, nullptr);
  EXPECT_EQ(a[0], std::max_element(probs.begin(), probs.begin() + 6) - probs.begin());
  EXPECT_EQ(a[1], std::max_element(probs.begin() + 6, probs.end()) - (probs.begin() + 6));
}

TEST(Policy, SeedDecidesTheWeights) {
  Policy a(Mlp(), {{4}}, {{2}}, 7), b(Mlp(), {{4}}, {{2}}, 7), c(Mlp(), {{4}}, {{2}}, 8);
  EXPECT_EQ(a.flat_parameters(), b.flat_parameters());
  EXPECT_NE(a.flat_parameters(), c.flat_parameters());
}

TEST(Policy, MlpActorAndCriticAreSeparateUnlessShared) {
  PolicyConfig c = Mlp();
  Policy separate(c, {{4}}, {{2}}, 1);
  c.shared_trunk = true;
  Policy shared(c, {{4}}, {{2}}, 1);
  const int64_t trunk = (4 * 16 + 16) + (16 * 16 + 16);
  const int64_t heads = (16 * 2 + 2) + (16 + 1);
  EXPECT_EQ(shared.num_parameters(), trunk + heads);
  EXPECT_EQ(separate.num_parameters(), 2 * trunk + heads);
}

TEST(Policy, CnnTakesThePushersImageAndActionShape) {
  // the future pusher: a 1 x 100 x 100 binary image, MultiDiscrete(21, 31, 21, 31)
  PolicyConfig c;
  c.type = "cnn";
  c.activation = "relu";  // convs default to 32x8s4, 64x4s2, 64x3s1 and a 512 linear layer
  Policy p(c, {{1, 100, 100}}, {{21, 31, 21, 31}}, 1);
  // 100 -> 24 -> 11 -> 9 pixels
  const int64_t convs = (32 * 1 * 64 + 32) + (64 * 32 * 16 + 64) + (64 * 64 * 9 + 64);
  const int64_t linear = 64 * 9 * 9 * 512 + 512;
  const int64_t heads = 512 * 104 + 104 + 512 + 1;
  EXPECT_EQ(p.num_parameters(), convs + linear + heads);
  std::vector<float> obs(2 * 100 * 100, 0.0F);
  for (size_t i = 0; i < obs.size(); i += 7) obs[i] = 1.0F;
  std::mt19937_64 rng(1);
  int a[8];
  float lp[2], v[2];
  p.act(obs.data(), nullptr, 2, rng, false, a, lp, v);
  const int n[4] = {21, 31, 21, 31};
  for (int i = 0; i < 8; ++i) {
    EXPECT_GE(a[i], 0);
    EXPECT_LT(a[i], n[i % 4]);
  }
  // near-uniform start: log-prob close to -log(21*31*21*31)
  EXPECT_NEAR(lp[0], -std::log(21.0 * 31 * 21 * 31), 0.1);
}

TEST(Policy, CnnRejectsImagesTheConvolutionsCannotTake) {
  PolicyConfig c;
  c.type = "cnn";
  EXPECT_THROW(Policy(c, {{1, 12, 12}}, {{4}}, 1), Error);  // 8x8 stride 4, then 4x4 stride 2: nothing left
  EXPECT_THROW(Policy(c, {{16}}, {{4}}, 1), Error);         // not an image
}

TEST(Policy, TheTorchPluginLoadsOnFirstUseAndSetsTheBlasThreads) {
  // libtorch lives in a plugin (docs/rl.md); it is found where the build put it
  EXPECT_TRUE(std::filesystem::exists(internal::TorchPluginPath())) << internal::TorchPluginPath();
  SetTorchThreads(1);
  Policy policy(PolicyConfig{}, ObsSpec{{4}}, ActionSpec{{2}}, 0);
  EXPECT_TRUE(internal::TorchLoaded());
  // debian's libtorch calls libblas.so.3, which scripts/setup makes openblas; its own thread pool
  // must follow torch's count, or training oversubscribes the cores (docs/pusher.md)
  void* blas = dlopen("libblas.so.3", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(blas, nullptr) << "libblas.so.3 is not loaded with libtorch";
  using GetThreads = int (*)();
  auto get = reinterpret_cast<GetThreads>(dlsym(blas, "openblas_get_num_threads"));
  ASSERT_NE(get, nullptr) << "libblas.so.3 is not openblas (scripts/setup installs libopenblas0-pthread)";
  EXPECT_EQ(get(), 1);
  SetTorchThreads(2);
  EXPECT_EQ(get(), 2);
  SetTorchThreads(1);
  dlclose(blas);
}

}  // namespace
}  // namespace pushtamp::rl
