#include "engine/rl/rollout_exchange.h"

#include <cstdint>
#include <cstring>

#include "engine/common/error.h"

namespace pushtamp::rl {

namespace {

constexpr int64_t kMagic = 0x70757368726f6c6cLL;  // "pushroll"

// appends plain values and vectors of them to a byte string
struct ByteWriter {
  std::string out;
  template <class T>
  void Value(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void Vector(const std::vector<T>& v) {
    Value(static_cast<int64_t>(v.size()));
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

// reads them back; running past the end is an error
struct ByteReader {
  const std::string& in;
  size_t at = 0;
  void Need(size_t n) const {
    if (n > in.size() - at) throw Error("rollout exchange: the packed rollout is cut short");
  }
  template <class T>
  T Value() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, in.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> Vector(size_t expected) {
    const int64_t n = Value<int64_t>();
    if (n < 0 || static_cast<size_t>(n) != expected) throw Error("rollout exchange: a vector has the wrong size");
    Need(static_cast<size_t>(n) * sizeof(T));
    std::vector<T> v(static_cast<size_t>(n));
    if (n > 0) std::memcpy(v.data(), in.data() + at, static_cast<size_t>(n) * sizeof(T));
    at += static_cast<size_t>(n) * sizeof(T);
    return v;
  }
};

}  // namespace

std::string PackRankRollout(const RolloutBuffer& b, const std::vector<EpisodeInfo>& episodes, const std::string& state) {
  ByteWriter w;
  w.Value(kMagic);
  for (int64_t v : {int64_t{b.num_steps}, int64_t{b.num_envs}, b.obs_size, int64_t{b.action_dims}, int64_t{b.mask_size}}) {
    w.Value(v);
  }
  w.Vector(b.obs);
  w.Vector(b.actions);
  w.Vector(b.masks);
  w.Vector(b.logprobs);
  w.Vector(b.values);
  w.Vector(b.rewards);
  w.Vector(b.dones);
  w.Vector(b.advantages);
  w.Vector(b.returns);
  w.Value(static_cast<int64_t>(episodes.size()));
  for (const EpisodeInfo& e : episodes) {
    w.Value(e.episode_return);
    w.Value(static_cast<int32_t>(e.length));
    w.Value(static_cast<uint8_t>(e.success ? 1 : 0));
    w.Value(static_cast<int32_t>(e.env));
  }
  w.Value(static_cast<int64_t>(state.size()));
  w.out += state;
  return w.out;
}

RankRollout UnpackRankRollout(const std::string& bytes) {
  ByteReader r{bytes};
  if (r.Value<int64_t>() != kMagic) throw Error("rollout exchange: not a packed rollout");
  int64_t shape[5];
  for (int64_t& v : shape) v = r.Value<int64_t>();
  if (shape[0] < 0 || shape[1] < 0 || shape[2] < 0 || shape[3] < 0 || shape[4] < 0 || shape[0] > INT32_MAX ||
      shape[1] > INT32_MAX || shape[3] > INT32_MAX || shape[4] > INT32_MAX) {
    throw Error("rollout exchange: a bad rollout shape");
  }
  RankRollout out;
  RolloutBuffer& b = out.buffer;
  b.num_steps = static_cast<int>(shape[0]);
  b.num_envs = static_cast<int>(shape[1]);
  b.obs_size = shape[2];
  b.action_dims = static_cast<int>(shape[3]);
  b.mask_size = static_cast<int>(shape[4]);
  const auto n = static_cast<size_t>(b.num_steps) * static_cast<size_t>(b.num_envs);
  b.obs = r.Vector<float>(n * static_cast<size_t>(b.obs_size));
  b.actions = r.Vector<int64_t>(n * static_cast<size_t>(b.action_dims));
  b.masks = r.Vector<uint8_t>(n * static_cast<size_t>(b.mask_size));
  b.logprobs = r.Vector<float>(n);
  b.values = r.Vector<float>(n);
  b.rewards = r.Vector<float>(n);
  b.dones = r.Vector<uint8_t>(n);
  b.advantages = r.Vector<float>(n);
  b.returns = r.Vector<float>(n);
  const int64_t episodes = r.Value<int64_t>();
  if (episodes < 0 || static_cast<size_t>(episodes) > n) throw Error("rollout exchange: a bad episode count");
  for (int64_t i = 0; i < episodes; ++i) {
    EpisodeInfo e;
    e.episode_return = r.Value<float>();
    e.length = r.Value<int32_t>();
    e.success = r.Value<uint8_t>() != 0;
    e.env = r.Value<int32_t>();
    out.episodes.push_back(e);
  }
  const int64_t length = r.Value<int64_t>();
  if (length < 0) throw Error("rollout exchange: a bad state length");
  r.Need(static_cast<size_t>(length));
  out.state = bytes.substr(r.at, static_cast<size_t>(length));
  if (r.at + static_cast<size_t>(length) != bytes.size()) throw Error("rollout exchange: bytes after the rollout");
  return out;
}

RolloutBuffer JoinRollouts(const std::vector<const RolloutBuffer*>& buffers) {
  if (buffers.empty()) throw Error("rollout exchange: no rollout to join");
  const RolloutBuffer& f = *buffers.front();
  for (const RolloutBuffer* b : buffers) {
    if (b->num_steps != f.num_steps || b->num_envs != f.num_envs || b->obs_size != f.obs_size ||
        b->action_dims != f.action_dims || b->mask_size != f.mask_size) {
      throw Error("rollout exchange: the ranks' rollouts differ in shape");
    }
  }
  const int ranks = static_cast<int>(buffers.size());
  RolloutBuffer j(f.num_steps, f.num_envs * ranks, f.obs_size, f.action_dims, f.mask_size);
  // copies `width` values per transition from rank r's (t, e) to the joined (t, r * n + e)
  auto copy = [&](auto member, size_t width) {
    for (int t = 0; t < f.num_steps; ++t) {
      for (int r = 0; r < ranks; ++r) {
        const auto& src = buffers[static_cast<size_t>(r)]->*member;
        auto& dst = j.*member;
        const size_t from = static_cast<size_t>(t) * static_cast<size_t>(f.num_envs) * width;
        const size_t to = (static_cast<size_t>(t) * static_cast<size_t>(f.num_envs * ranks) +
                           static_cast<size_t>(r) * static_cast<size_t>(f.num_envs)) * width;
        std::copy(src.begin() + static_cast<std::ptrdiff_t>(from),
                  src.begin() + static_cast<std::ptrdiff_t>(from + static_cast<size_t>(f.num_envs) * width),
                  dst.begin() + static_cast<std::ptrdiff_t>(to));
      }
    }
  };
  copy(&RolloutBuffer::obs, static_cast<size_t>(f.obs_size));
  copy(&RolloutBuffer::actions, static_cast<size_t>(f.action_dims));
  copy(&RolloutBuffer::masks, static_cast<size_t>(f.mask_size));
  copy(&RolloutBuffer::logprobs, 1);
  copy(&RolloutBuffer::values, 1);
  copy(&RolloutBuffer::rewards, 1);
  copy(&RolloutBuffer::dones, 1);
  copy(&RolloutBuffer::advantages, 1);
  copy(&RolloutBuffer::returns, 1);
  return j;
}

std::string PackFloats(const std::vector<float>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
}

std::vector<float> UnpackFloats(const std::string& bytes) {
  if (bytes.size() % sizeof(float) != 0) throw Error("rollout exchange: the parameters are not whole floats");
  std::vector<float> v(bytes.size() / sizeof(float));
  if (!v.empty()) std::memcpy(v.data(), bytes.data(), bytes.size());
  return v;
}

}  // namespace pushtamp::rl
