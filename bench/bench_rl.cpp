// rl throughput: environment steps/s, policy inference, and ppo updates/s for the cnn at the
// pusher's 100 x 100 input. torch threads are the benchmark argument (1 or 2 cores).
#include <random>

#include <benchmark/benchmark.h>

#include "engine/common/assets.h"
#include "engine/rl/config.h"
#include "engine/rl/policy.h"
#include "engine/rl/ppo.h"
#include "engine/rl/trainer.h"
#include "engine/rl/vec_env.h"

namespace {

using namespace pushtamp::rl;

TrainConfig PusherConfig() { return LoadTrainConfig(pushtamp::AssetPath("config/rl/pusher_cnn_ppo.json").string()); }

// the pusher's shapes: a 1 x 100 x 100 binary image, MultiDiscrete(21, 31, 21, 31)
const ObsSpec kPusherObs{{1, 100, 100}};
const ActionSpec kPusherActions{{21, 31, 21, 31}};

void VecEnvSteps(benchmark::State& state, const TrainConfig& c) {
  const int threads = static_cast<int>(state.range(0));
  VecEnv envs(MakeEnvFactory(c.env_name, c.env_params, c.source), 8, threads);
  envs.seed(1);
  std::mt19937_64 rng(0);
  std::vector<int> actions(static_cast<size_t>(8 * envs.action_spec().dims()));
  for (auto _ : state) {
    for (size_t i = 0; i < actions.size(); ++i) {
      actions[i] = static_cast<int>(rng() % static_cast<uint64_t>(envs.action_spec().nvec[i % envs.action_spec().dims()]));
    }
    envs.step(actions.data());
    benchmark::DoNotOptimize(envs.obs());
  }
  state.SetItemsProcessed(state.iterations() * 8);
}

void BM_CartPoleVecEnvSteps(benchmark::State& state) {
  VecEnvSteps(state, LoadTrainConfig(pushtamp::AssetPath("config/rl/cartpole_ppo.json").string()));
}
BENCHMARK(BM_CartPoleVecEnvSteps)->Arg(1)->Arg(2)->UseRealTime();

// gridpush drawn at 2 x 100 x 100 (the env of pusher_cnn_ppo.json)
void BM_GridPush100VecEnvSteps(benchmark::State& state) { VecEnvSteps(state, PusherConfig()); }
BENCHMARK(BM_GridPush100VecEnvSteps)->Arg(1)->Arg(2)->UseRealTime();

// one batched forward pass of the fig.-5 cnn for 8 observations (what a rollout step costs)
void BM_PusherCnnAct8(benchmark::State& state) {
  SetTorchThreads(static_cast<int>(state.range(0)));
  const Policy policy(PusherConfig().policy, kPusherObs, kPusherActions, 1);
  std::vector<float> obs(static_cast<size_t>(8 * kPusherObs.size()));
  std::mt19937_64 rng(0);
  for (float& v : obs) v = (rng() % 4 == 0) ? 1.0F : 0.0F;
  std::vector<int> actions(32);
  std::vector<float> logp(8), values(8);
  for (auto _ : state) policy.act(obs.data(), nullptr, 8, rng, false, actions.data(), logp.data(), values.data());
  state.SetItemsProcessed(state.iterations() * 8);
}
BENCHMARK(BM_PusherCnnAct8)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// one ppo update (4 epochs x 4 minibatches of 128) on a 512-sample rollout of 100 x 100 images
void BM_PusherCnnPpoUpdate(benchmark::State& state) {
  SetTorchThreads(static_cast<int>(state.range(0)));
  const TrainConfig c = PusherConfig();
  Policy policy(c.policy, kPusherObs, kPusherActions, 1);
  PpoUpdater updater(policy, c.ppo);
  RolloutBuffer b(c.ppo.num_steps, c.ppo.num_envs, kPusherObs.size(), kPusherActions.dims(), 0);
  std::mt19937_64 rng(0);
  for (float& v : b.obs) v = (rng() % 4 == 0) ? 1.0F : 0.0F;
  for (int i = 0; i < b.size(); ++i) {
    for (int d = 0; d < 4; ++d) b.actions[i * 4 + d] = static_cast<int64_t>(rng() % kPusherActions.nvec[d]);
    b.logprobs[i] = -12.5F;
    b.advantages[i] = static_cast<float>(static_cast<int>(rng() % 200) - 100) / 100.0F;
    b.returns[i] = b.advantages[i];
  }
  int64_t index = 0;
  for (auto _ : state) benchmark::DoNotOptimize(updater.update(b, index++, 1000, rng));
  state.SetItemsProcessed(state.iterations());  // items/s = ppo updates/s
  state.counters["samples"] = b.size();
}
BENCHMARK(BM_PusherCnnPpoUpdate)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

// a whole trainer step at 100 x 100: rollout of 8 envs x 64 steps, gae, ppo update
void BM_PusherCnnTrainerStep(benchmark::State& state) {
  TrainConfig c = PusherConfig();
  c.torch_threads = static_cast<int>(state.range(0));
  Trainer trainer(c);
  trainer.initialize();
  for (auto _ : state) benchmark::DoNotOptimize(trainer.step());
  state.SetItemsProcessed(state.iterations() * c.batch_size());  // items/s = environment steps/s
  state.counters["updates_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PusherCnnTrainerStep)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
