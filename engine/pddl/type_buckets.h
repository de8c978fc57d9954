#pragma once

#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>

namespace pushtamp::pddl::internal {

// type-based exploration (xie, mueller, holte, imai 2014): entries bucketed by a type, here (h, g);
// a pop takes a uniformly random entry of a uniformly random non-empty bucket. seeded, so a search
// using it is deterministic
template <typename E>
class TypeBuckets {
 public:
  explicit TypeBuckets(uint64_t seed) : rng_(seed) {}
  void Push(int h, int g, const E& e) {
    const uint64_t type = (static_cast<uint64_t>(static_cast<uint32_t>(h)) << 32) | static_cast<uint32_t>(g);
    auto [it, fresh] = index_.try_emplace(type, static_cast<int>(buckets_.size()));
    if (fresh) buckets_.push_back({});
    Bucket& b = buckets_[it->second];
    if (b.items.empty()) {
      b.live_pos = static_cast<int>(live_.size());
      live_.push_back(it->second);
    }
    b.items.push_back(e);
    ++size_;
  }
  // requires !empty()
  E Pop() {
    const size_t k = std::uniform_int_distribution<size_t>(0, live_.size() - 1)(rng_);
    Bucket& b = buckets_[live_[k]];
    const size_t i = std::uniform_int_distribution<size_t>(0, b.items.size() - 1)(rng_);
    E e = b.items[i];
    b.items[i] = b.items.back();
    b.items.pop_back();
    if (b.items.empty()) {
      // swap the bucket out of the live list
      const int moved = live_.back();
      live_[k] = moved;
      buckets_[moved].live_pos = static_cast<int>(k);
      live_.pop_back();
    }
    --size_;
    return e;
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

 private:
  struct Bucket {
    std::vector<E> items;
    int live_pos = -1;
  };
  std::mt19937_64 rng_;
  std::unordered_map<uint64_t, int> index_;  // type -> bucket
  std::vector<Bucket> buckets_;
  std::vector<int> live_;  // non-empty buckets
  size_t size_ = 0;
};

}  // namespace pushtamp::pddl::internal
