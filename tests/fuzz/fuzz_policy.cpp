// what checkpoints (checkpoint.pt) and exported policies (policy.pt) hold beside their tensors,
// as the project reads it: the first byte picks the reader, the rest is the text.
//   0 the trainer state (checkpoint "state": Trainer::load_checkpoint's ParseTrainerState)
//   1 the network architecture (policy.pt "architecture": LoadExportedPolicy's ParseArchitecture)
//   2 a vector of two cart-poles' state (VecEnv::load_state, inside the trainer state)
//   3 a grid-push env's state, then observed and masked as the trainer would next
//   4 a cart-pole's state, then stepped and observed
// not fuzzed here: libtorch's own archive readers (torch::serialize::InputArchive::load_from,
// torch::jit::load, in the dlopen'ed plugin engine/rl/torch/); the plugin turns their exceptions
// into pushtamp::Error (tests/rl/ppo_test.cpp feeds them truncated and foreign files).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/rl/cartpole.h"
#include "engine/rl/checkpoint_state.h"
#include "engine/rl/gridpush.h"
#include "engine/rl/vec_env.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  if (size == 0) return 0;
  const std::string text = fuzz::Text(data + 1, size - 1);
  switch (data[0] % 5) {
    case 0: fuzz::Load([&] { rl::ParseTrainerState(text); }); break;
    case 1: fuzz::Load([&] { rl::ParseArchitecture(text); }); break;
    case 2:
      fuzz::Load([&] {
        rl::VecEnv envs([] { return std::make_unique<rl::CartPole>(); }, 2, 1);
        envs.load_state(text);
      });
      break;
    case 3:
      fuzz::Load([&] {
        rl::GridPushParams p;
        p.mask_start = true;
        rl::GridPush env(p);
        env.load_state(text);
        std::vector<float> obs(static_cast<size_t>(env.obs_spec().size()));
        std::vector<std::uint8_t> mask(static_cast<size_t>(env.action_spec().mask_size()));
        env.observe(obs.data());
        env.action_mask(mask.data());
      });
      break;
    default:
      fuzz::Load([&] {
        rl::CartPole env;
        env.load_state(text);
        std::vector<float> obs(static_cast<size_t>(env.obs_spec().size()));
        env.observe(obs.data());
        const int push = 1;
        for (int k = 0; k < 3; ++k) {
          const rl::StepResult r = env.step(&push);
          if (r.terminated || r.truncated) break;
        }
      });
      break;
  }
  return 0;
}
