// finds and loads the torch plugin (engine/rl/internal/torch_backend.h)
#include "engine/rl/internal/torch_backend.h"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>

#include "engine/common/error.h"
#include "engine/rl/policy.h"

namespace pushtamp::rl::internal {

namespace {

// the thread count asked for (SetTorchThreads), applied also when the plugin loads later
std::atomic<int> requested_torch_threads{0};

std::once_flag load_once;
std::atomic<const TorchBackend*> loaded{nullptr};

const TorchBackend* Load() {
  const std::filesystem::path path = TorchPluginPath();
  if (!std::filesystem::exists(path)) {
    throw FileError(path.string(), "the torch plugin of engine/rl is missing (build the target pushtamp_rl_torch, "
                                   "or point PUSHTAMP_RL_TORCH_PLUGIN at libpushtamp_rl_torch.so)");
  }
  // local: the plugin's own copies of pushtamp symbols must not interpose on the program's
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw FileError(path.string(), std::string("cannot load the torch plugin: ") + dlerror());
  using Entry = const TorchBackend* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, "pushtamp_rl_torch_backend"));
  if (!entry) throw FileError(path.string(), "not the torch plugin: it lacks pushtamp_rl_torch_backend");
  const TorchBackend* backend = entry();
  if (const int n = requested_torch_threads.load(); n > 0) backend->SetThreads(n);
  // never unloaded: policies made by it hold its code until the process ends
  return backend;
}

}  // namespace

std::filesystem::path TorchPluginPath() {
  if (const char* env = std::getenv("PUSHTAMP_RL_TORCH_PLUGIN"); env && *env) return env;
  return PUSHTAMP_RL_TORCH_PLUGIN;
}

const TorchBackend& Torch() {
  // call_once rethrows a failed load and lets the next call try again
  std::call_once(load_once, [] { loaded = Load(); });
  return *loaded.load();
}

bool TorchLoaded() { return loaded.load() != nullptr; }

}  // namespace pushtamp::rl::internal

namespace pushtamp::rl {

void SetTorchThreads(int n) {
  // without a loaded plugin there is nothing to set yet: remember it for when a policy loads it
  internal::requested_torch_threads = std::max(1, n);
  if (internal::TorchLoaded()) internal::Torch().SetThreads(std::max(1, n));
}

}  // namespace pushtamp::rl
