#include "engine/rl/ppo.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/rl/internal/torch_backend.h"
#include "engine/rl/trainer.h"
#include "tests/support/test_support.h"

namespace pushtamp::rl {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d = ::pushtamp::testing_support::TestTempDir() / ("pushtamp_rl_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TrainConfig Small(const std::string& env) {
  TrainConfig c = LoadTrainConfig(AssetPath("config/rl/" + env + "_ppo.json").string());
  c.ppo.num_envs = 4;
  c.ppo.num_steps = 16;
  c.ppo.num_minibatches = 2;
  c.ppo.update_epochs = 2;
  c.ppo.total_steps = 64 * 10;
  c.torch_threads = 1;
  return c;
}

// a one-state bandit: action 0 has positive advantage, action 1 negative
RolloutBuffer Bandit() {
  RolloutBuffer b(8, 8, 4, 1, 0);
  for (int i = 0; i < b.size(); ++i) {
    b.actions[i] = i % 2;
    b.advantages[i] = i % 2 == 0 ? 1.0F : -1.0F;
    b.logprobs[i] = std::log(0.5F);
    b.values[i] = 0.0F;
    b.returns[i] = b.advantages[i];
  }
  return b;
}

TEST(Ppo, UpdateFavoursTheAdvantagedAction) {
  PolicyConfig pc;
  pc.mlp_hidden = {8};
  Policy policy(pc, {{4}}, {{2}}, 1);
  PpoConfig c;
  c.num_envs = 8;
  c.num_steps = 8;
  c.num_minibatches = 2;
  c.update_epochs = 4;
  c.learning_rate = 0.01;
  c.ent_coef = 0.0;
  PpoUpdater updater(policy, c);
  const float obs[4] = {0, 0, 0, 0};
  const float before = policy.probabilities(obs, nullptr)[0];
  RolloutBuffer b = Bandit();
  b.logprobs.assign(b.size(), std::log(before));  // action 0 ...
  for (int i = 1; i < b.size(); i += 2) b.logprobs[i] = std::log(1.0F - before);  // ... and 1 under pi_old
  std::mt19937_64 rng(0);
  const UpdateStats s = updater.update(b, 0, 10, rng);
  const float after = policy.probabilities(obs, nullptr)[0];
  EXPECT_GT(after, before + 0.05F);
  // the policy moved away from pi_old during the epochs, so the measured kl is positive
  EXPECT_GT(s.approx_kl, 1e-5);
  // (the clip fraction is checked against ratios counted by hand in StatsMeasureTheRatioToTheOldPolicy)
  EXPECT_EQ(s.epochs, 4);
  EXPECT_DOUBLE_EQ(s.learning_rate, 0.01);
  // the clipped surrogate stops pushing once the ratio leaves 1 +- clip: ratio of action 0 ends near 1.2
  EXPECT_LT(after / before, 1.2F + 0.15F);
}

// with a zero learning rate the network stays put, so every minibatch sees the same ratios to
// pi_old: action 0's old probability is the current one / 1.5 (ratio 1.5, outside 1 +- 0.2),
// action 1's is the current one (ratio 1). half the samples are each: approx_kl is
// 0.5 * ((1.5 - 1) - ln 1.5) and the clip fraction 0.5, exactly, whatever the shuffle.
TEST(Ppo, StatsMeasureTheRatioToTheOldPolicy) {
  PolicyConfig pc;
  pc.mlp_hidden = {8};
  Policy policy(pc, {{4}}, {{2}}, 1);
  PpoConfig c;
  c.num_envs = 8;
  c.num_steps = 8;
  c.num_minibatches = 2;
  c.update_epochs = 3;
  c.learning_rate = 0.0;
  c.anneal_lr = false;
  c.clip_coef = 0.2;
  c.anneal_clip = false;
  c.target_kl = 0.0;
  PpoUpdater updater(policy, c);
  const float obs[4] = {0, 0, 0, 0};
  const std::vector<float> p = policy.probabilities(obs, nullptr);
  RolloutBuffer b = Bandit();
  for (int i = 0; i < b.size(); ++i) b.logprobs[i] = i % 2 == 0 ? std::log(p[0] / 1.5F) : std::log(p[1]);
  const std::vector<float> weights = policy.flat_parameters();
  std::mt19937_64 rng(0);
  const UpdateStats s = updater.update(b, 0, 1, rng);
  EXPECT_EQ(policy.flat_parameters(), weights);
  EXPECT_EQ(s.epochs, 3);
  EXPECT_NEAR(s.approx_kl, 0.5 * (0.5 - std::log(1.5)), 1e-5);
  EXPECT_NEAR(s.clip_fraction, 0.5, 1e-9);
  // the same ratios inside the clip range: nothing is clipped, the kl is smaller
  for (int i = 0; i < b.size(); i += 2) b.logprobs[i] = std::log(p[0] / 1.1F);
  const UpdateStats t = updater.update(b, 0, 1, rng);
  EXPECT_NEAR(t.approx_kl, 0.5 * (0.1 - std::log(1.1)), 1e-5);
  EXPECT_EQ(t.clip_fraction, 0.0);
  // a ratio of its own for every sample, on both sides of 1 and of the clip range: the clip
  // fraction is the share outside 1 +- 0.2 and the kl the mean of (r - 1) - ln r, counted here
  const double ratios[] = {0.5, 0.75, 0.79, 0.81, 0.95, 1.0, 1.05, 1.19, 1.21, 1.3, 1.5, 2.0, 0.7, 1.1, 0.9, 1.25};
  const int n_ratios = static_cast<int>(std::size(ratios));
  int outside = 0;
  double kl = 0.0;
  for (int i = 0; i < b.size(); ++i) {
    const double r = ratios[i % n_ratios];
    b.logprobs[i] = static_cast<float>(std::log(p[static_cast<size_t>(i % 2)] / r));
    outside += std::abs(r - 1.0) > 0.2 ? 1 : 0;
    kl += (r - 1.0) - std::log(r);
  }
  ASSERT_GT(outside, 0);
  ASSERT_LT(outside, b.size());
  const UpdateStats m = updater.update(b, 0, 1, rng);
  EXPECT_NEAR(m.clip_fraction, static_cast<double>(outside) / b.size(), 1e-9);
  EXPECT_NEAR(m.approx_kl, kl / b.size(), 1e-5);
}

TEST(Ppo, LearningRateAndClipAnnealLinearly) {
  Policy policy(PolicyConfig{}, {{4}}, {{2}}, 1);
  PpoConfig c;
  c.num_envs = 8;
  c.num_steps = 8;
  c.learning_rate = 1e-3;
  c.anneal_clip = true;
  PpoUpdater updater(policy, c);
  std::mt19937_64 rng(0);
  const RolloutBuffer b = Bandit();
  EXPECT_NEAR(updater.update(b, 0, 4, rng).learning_rate, 1e-3, 1e-12);
  const UpdateStats half = updater.update(b, 2, 4, rng);
  EXPECT_NEAR(half.learning_rate, 5e-4, 1e-12);
  EXPECT_NEAR(half.clip_coef, 0.1, 1e-12);
}

TEST(Ppo, TargetKlStopsTheEpochsEarly) {
  Policy policy(PolicyConfig{}, {{4}}, {{2}}, 1);
  PpoConfig c;
  c.num_envs = 8;
  c.num_steps = 8;
  c.learning_rate = 0.05;
  c.update_epochs = 50;
  c.target_kl = 1e-4;
  PpoUpdater updater(policy, c);
  std::mt19937_64 rng(0);
  const UpdateStats s = updater.update(Bandit(), 0, 1, rng);
  EXPECT_LT(s.epochs, 50);
}

TEST(Ppo, MasksAreAppliedInTheUpdateAsWhenActing) {
  // one epoch, one minibatch: its ratios are measured before the first optimiser step, so
  // they are exactly 1 only if the update masks the logits the way act() did
  TrainConfig c = Small("gridpush");
  c.env_params["mask_start"] = true;
  c.ppo.update_epochs = 1;
  c.ppo.num_minibatches = 1;
  Trainer t(c);
  t.initialize();
  t.step();
  EXPECT_LT(t.history().back().ppo.approx_kl, 1e-6);
  EXPECT_EQ(t.history().back().ppo.clip_fraction, 0.0);
  // the same without the mask in the environment is a different (unmasked) run, also consistent
  c.env_params["mask_start"] = false;
  Trainer u(c);
  u.initialize();
  u.step();
  EXPECT_LT(u.history().back().ppo.approx_kl, 1e-6);
  // and a masked run's episodes never push off the marker: no step costs the wrong-start penalty
  c.env_params["mask_start"] = true;
  Trainer m(c);
  m.initialize();
  const EvalResult e = m.evaluate(16, false, 5);
  EXPECT_GT(e.mean_return / e.mean_length, -0.05 - 0.5 - 1e-6);  // worst masked step: -0.05 - progress lost
  EXPECT_GT(e.success_rate, 0.05);  // random ends still hit the goal sometimes once the start is right
}

void ExpectResumeIsExact(const std::string& env) {
  const fs::path dir = TempDir("resume_" + env);
  const TrainConfig config = Small(env);
  Trainer straight(config);
  straight.initialize();
  straight.step();
  straight.step();
  straight.save_checkpoint(dir / "ckpt.pt");
  EXPECT_FALSE(fs::exists(dir / "ckpt.pt.tmp"));
  straight.step();
  const UpdateMetrics expected = straight.history().back();

  Trainer resumed(config);
  resumed.initialize();
  const std::vector<float> fresh = resumed.policy().flat_parameters();
  resumed.load_checkpoint(dir / "ckpt.pt");
  EXPECT_NE(resumed.policy().flat_parameters(), fresh);
  EXPECT_EQ(resumed.updates_done(), 2);
  EXPECT_EQ(resumed.global_step(), 2 * config.batch_size());
  resumed.step();
  const UpdateMetrics got = resumed.history().back();
  // bit-for-bit: same weights, same losses, same episodes
  EXPECT_EQ(resumed.policy().flat_parameters(), straight.policy().flat_parameters());
  EXPECT_EQ(got.update, 3);
  EXPECT_EQ(got.global_step, expected.global_step);
  EXPECT_EQ(got.ppo.policy_loss, expected.ppo.policy_loss);
  EXPECT_EQ(got.ppo.value_loss, expected.ppo.value_loss);
  EXPECT_EQ(got.ppo.approx_kl, expected.ppo.approx_kl);
  EXPECT_EQ(got.mean_return, expected.mean_return);
  EXPECT_EQ(got.window_episodes, expected.window_episodes);
  // and the update after that, too (the optimiser's moments were restored)
  straight.step();
  resumed.step();
  EXPECT_EQ(resumed.policy().flat_parameters(), straight.policy().flat_parameters());
}

TEST(Checkpoint, ResumeReproducesTheNextUpdateExactlyMlp) { ExpectResumeIsExact("cartpole"); }
TEST(Checkpoint, ResumeReproducesTheNextUpdateExactlyCnn) { ExpectResumeIsExact("gridpush"); }

TEST(Checkpoint, CorruptFilesGiveAClearError) {
  const fs::path dir = TempDir("corrupt");
  Trainer t(Small("cartpole"));
  t.initialize();
  t.step();
  t.save_checkpoint(dir / "good.pt");
  {
    std::ofstream(dir / "garbage.pt") << "this is not a checkpoint";
  }
  {
    std::ifstream in(dir / "good.pt", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir / "truncated.pt", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  for (const char* name : {"garbage.pt", "truncated.pt", "missing.pt"}) {
    Trainer u(Small("cartpole"));
    u.initialize();
    try {
      u.load_checkpoint(dir / name);
      ADD_FAILURE() << name << " loaded";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
      EXPECT_TRUE(msg.find("not a readable checkpoint") != std::string::npos ||
                  msg.find("not found") != std::string::npos)
          << msg;
    }
  }
  // a torch archive that is not a checkpoint (exported weights)
  t.export_policy(dir / "weights.pt");
  Trainer w(Small("cartpole"));
  w.initialize();
  EXPECT_THROW(w.load_checkpoint(dir / "weights.pt"), Error);
}

TEST(Checkpoint, MismatchedRunGivesAClearError) {
  const fs::path dir = TempDir("mismatch");
  Trainer t(Small("cartpole"));
  t.initialize();
  t.step();
  t.save_checkpoint(dir / "cartpole.pt");
  Trainer other_env(Small("gridpush"));
  other_env.initialize();
  try {
    other_env.load_checkpoint(dir / "cartpole.pt");
    ADD_FAILURE() << "loaded a cartpole checkpoint into gridpush";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not match this run"), std::string::npos) << e.what();
  }
  TrainConfig wider = Small("cartpole");
  wider.policy.mlp_hidden = {32, 32};
  Trainer other_net(wider);
  other_net.initialize();
  EXPECT_THROW(other_net.load_checkpoint(dir / "cartpole.pt"), Error);
  // and the failed loads left the trainer usable
  EXPECT_EQ(other_net.step(), Status::IN_PROGRESS);
}

TEST(Export, WeightsLoadThroughTheTorchScriptLoaderByName) {
  const fs::path dir = TempDir("export");
  Trainer t(Small("gridpush"));
  t.initialize();
  t.step();
  t.export_policy(dir / "policy.pt");
  std::string architecture;
  const std::vector<NamedTensor> tensors = LoadExportedWeights(dir / "policy.pt", &architecture);
  EXPECT_EQ(architecture, t.policy().describe());
  std::vector<std::string> names;
  std::vector<float> flat;
  for (const NamedTensor& n : tensors) {
    names.push_back(n.name);
    flat.insert(flat.end(), n.values.begin(), n.values.end());
  }
  const std::vector<std::string> expected = {
      "trunk.0.weight", "trunk.0.bias", "trunk.2.weight", "trunk.2.bias", "trunk.4.weight", "trunk.4.bias",
      "trunk.7.weight", "trunk.7.bias", "pi.0.weight",    "pi.0.bias",    "pi.1.weight",    "pi.1.bias",
      "pi.2.weight",    "pi.2.bias",    "pi.3.weight",    "pi.3.bias",    "v.weight",       "v.bias"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(flat, t.policy().flat_parameters());
  EXPECT_EQ(tensors[0].shape, (std::vector<int64_t>{16, 2, 3, 3}));
  EXPECT_EQ(tensors[2].shape, (std::vector<int64_t>{32, 16, 1, 1}));

  // a policy built from another seed takes the weights over exactly
  Policy copy(t.config().policy, t.policy().obs_spec(), t.policy().action_spec(), 999);
  ImportPolicyWeights(copy, dir / "policy.pt");
  EXPECT_EQ(copy.flat_parameters(), t.policy().flat_parameters());
  Policy wrong(PolicyConfig{}, {{4}}, {{2}}, 1);
  EXPECT_THROW(ImportPolicyWeights(wrong, dir / "policy.pt"), Error);
}

// python check of docs/rl.md: rebuilds the network from the documented architecture, loads
// the export with torch.jit.load, and compares probabilities. python3-torch comes from scripts/setup
// (debian's build of the same torch 1.13 as libtorch-dev); /usr/bin/python3 first, as a python
// of a version manager (pyenv) on the path does not see debian's packages.
TEST(Export, PythonRebuildsTheNetworkFromTheDocs) {
  std::string python;
  for (const char* candidate : {"/usr/bin/python3", "python3"}) {
    if (std::system((std::string(candidate) + " -c 'import torch' > /dev/null 2>&1").c_str()) == 0) {
      python = candidate;
      break;
    }
  }
  ASSERT_FALSE(python.empty()) << "no python3 with torch: scripts/setup installs debian's python3-torch";
  const fs::path dir = TempDir("python");
  std::string cmd = python + " " + std::string(PUSHTAMP_TEST_DATA_DIR) + "/rebuild_policy.py";
  for (const std::string env : {"gridpush", "cartpole"}) {
    Trainer t(Small(env));
    t.initialize();
    t.step();
    t.export_policy(dir / (env + ".pt"));
    // a fixed observation: alternate ones and zeros
    const int64_t n = t.policy().obs_spec().size();
    std::vector<float> obs(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) obs[i] = (i % 3 == 0) ? 1.0F : 0.0F;
    const std::vector<float> probs = t.policy().probabilities(obs.data(), nullptr);
    float value = 0;
    t.policy().values(obs.data(), 1, &value);
    std::ofstream expect(dir / (env + ".txt"));
    expect.precision(9);
    for (float p : probs) expect << p << ' ';
    expect << '\n' << value << '\n';
    expect.close();
    cmd += " " + (dir / (env + ".pt")).string() + " " + (dir / (env + ".txt")).string();
  }
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// the weights of a small exported mlp policy, read back by name, and a policy of the same
// architecture from another seed to load them into
struct Exported {
  fs::path file;
  std::vector<NamedTensor> tensors;
};
Exported ExportSmall(const fs::path& dir, const Policy& p) {
  Exported e{dir / "policy.pt", {}};
  ExportPolicyWeights(p, e.file);
  e.tensors = LoadExportedWeights(e.file, nullptr);
  return e;
}
PolicyConfig SmallMlp() {
  PolicyConfig c;
  c.mlp_hidden = {16};
  return c;
}

// a file that lacks a parameter (a head's bias) is refused naming the parameter and the file, and
// nothing is loaded; before, the head kept its initial weights, silently
TEST(Export, AFileMissingAParameterIsRefusedNamingIt) {
  const Policy p(SmallMlp(), {{4}}, {{3, 2}}, 1);
  Exported e = ExportSmall(TempDir("missing"), p);
  Policy q(SmallMlp(), {{4}}, {{3, 2}}, 7);
  const std::vector<float> before = q.flat_parameters();
  std::vector<NamedTensor> lacking = e.tensors;
  const auto it = std::find_if(lacking.begin(), lacking.end(), [](const NamedTensor& t) { return t.name == "pi.1.bias"; });
  ASSERT_NE(it, lacking.end());
  lacking.erase(it);
  const std::string error = testing_support::ErrorOf([&] { internal::Torch().CopyWeights(q, lacking, e.file); });
  EXPECT_NE(error.find("parameter 'pi.1.bias' is missing"), std::string::npos) << error;
  EXPECT_NE(error.find(e.file.string()), std::string::npos) << error;
  EXPECT_EQ(q.flat_parameters(), before);
  // the whole file loads, exactly
  internal::Torch().CopyWeights(q, e.tensors, e.file);
  EXPECT_EQ(q.flat_parameters(), p.flat_parameters());
}

// a parameter of another shape with the same number of values (a transposed head) is refused
// naming it and both shapes; before, only the counts were compared and it loaded scrambled
TEST(Export, AParameterOfAnotherShapeIsRefusedNamingIt) {
  const Policy p(SmallMlp(), {{4}}, {{3, 2}}, 1);
  Exported e = ExportSmall(TempDir("shape"), p);
  std::vector<NamedTensor> transposed = e.tensors;
  const auto it = std::find_if(transposed.begin(), transposed.end(), [](const NamedTensor& t) { return t.name == "pi.0.weight"; });
  ASSERT_NE(it, transposed.end());
  ASSERT_EQ(it->shape, (std::vector<int64_t>{3, 16}));
  it->shape = {16, 3};
  Policy q(SmallMlp(), {{4}}, {{3, 2}}, 7);
  const std::vector<float> before = q.flat_parameters();
  const std::string error = testing_support::ErrorOf([&] { internal::Torch().CopyWeights(q, transposed, e.file); });
  EXPECT_NE(error.find("parameter 'pi.0.weight' has shape [16, 3], this policy's is [3, 16]"), std::string::npos) << error;
  EXPECT_NE(error.find(e.file.string()), std::string::npos) << error;
  EXPECT_EQ(q.flat_parameters(), before);
  // a name the policy does not have
  std::vector<NamedTensor> extra = e.tensors;
  extra.push_back({"pi.9.bias", {2}, {0.0F, 0.0F}});
  const std::string unknown = testing_support::ErrorOf([&] { internal::Torch().CopyWeights(q, extra, e.file); });
  EXPECT_NE(unknown.find("parameter 'pi.9.bias' is not one of this policy's"), std::string::npos) << unknown;
}

}  // namespace
}  // namespace pushtamp::rl
