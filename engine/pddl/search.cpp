#include "engine/pddl/search.h"

#include <algorithm>
#include <cstring>
#include <queue>

#include <time.h>

#include "engine/common/error.h"
#include "engine/pddl/hill_climbing.h"
#include "engine/pddl/landmarks.h"
#include "engine/pddl/projection.h"
#include "engine/pddl/restarts.h"
#include "engine/pddl/type_buckets.h"

namespace pushtamp::pddl {

SearchOptions SearchOptionsByName(const std::string& name) {
  SearchOptions o;
  if (name == "lazy-ff") return o;
  if (name == "lazy-add") {
    o.heuristic = HeuristicKind::kAdd;
    return o;
  }
  if (name == "eager-ff" || name == "eager-add") {
    o.algorithm = SearchAlgorithm::kEagerGreedy;
    o.heuristic = name == "eager-ff" ? HeuristicKind::kFF : HeuristicKind::kAdd;
    return o;
  }
  if (name == "wastar") {
    o.algorithm = SearchAlgorithm::kWeightedAStar;
    o.preferred_operators = false;
    return o;
  }
  if (name == "astar") {
    o.algorithm = SearchAlgorithm::kAStar;
    o.heuristic = HeuristicKind::kMax;
    o.preferred_operators = false;
    return o;
  }
  if (name == "portfolio") {
    o.algorithm = SearchAlgorithm::kPortfolio;
    return o;
  }
  if (name == "lazy-lm-ff" || name == "lazy-lm") {
    o.landmarks = true;
    o.landmark_count_only = name == "lazy-lm";
    return o;
  }
  if (name == "lazy-ff-type" || name == "lazy-lm-type" || name == "lazy-lm-ff-type") {
    o.type_based = true;
    o.landmarks = name != "lazy-ff-type";
    o.landmark_count_only = name == "lazy-lm-type";
    return o;
  }
  if (name == "lazy-ff-restart") {
    o.restart_after_expansions = 1000;
    return o;
  }
  if (name == "ehc") {
    o.algorithm = SearchAlgorithm::kEnforcedHillClimbing;
    return o;
  }
  if (name == "bfs") {
    o.algorithm = SearchAlgorithm::kBreadthFirst;
    o.preferred_operators = false;
    return o;
  }
  throw Error("unknown search '" + name +
              "' (expected lazy-ff, lazy-add, eager-ff, eager-add, wastar, astar, bfs, ehc, lazy-lm, lazy-lm-ff, lazy-ff-type, lazy-lm-type, lazy-lm-ff-type, lazy-ff-restart or portfolio)");
}

void AddCounts(SearchStatistics& sum, const SearchStatistics& part) {
  sum.expanded += part.expanded;
  sum.generated += part.generated;
  sum.evaluated += part.evaluated;
  sum.reopened += part.reopened;
  sum.dead_ends += part.dead_ends;
  sum.restarts += part.restarts;
  if (part.best_h >= 0 && (sum.best_h < 0 || part.best_h < sum.best_h)) sum.best_h = part.best_h;
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// ---------- state registry ----------
StateRegistry::StateRegistry(int words, std::vector<uint64_t> key_mask) : words_(words), mask_(std::move(key_mask)) {
  if (mask_.empty()) mask_.assign(words_, ~uint64_t{0});
}

size_t StateRegistry::Hash(const uint64_t* bits) const {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  for (int w = 0; w < words_; ++w) {
    uint64_t x = (bits[w] & mask_[w]) + 0x9e3779b97f4a7c15ull * (w + 1);
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    h = (h ^ x) * 0xc4ceb9fe1a85ec53ull;
  }
  return static_cast<size_t>(h ^ (h >> 29));
}

bool StateRegistry::SameKey(const uint64_t* a, const uint64_t* b) const {
  for (int w = 0; w < words_; ++w)
    if ((a[w] ^ b[w]) & mask_[w]) return false;
  return true;
}

void StateRegistry::Grow() {
  size_t cap = table_.empty() ? 1024 : table_.size() * 2;
  table_.assign(cap, -1);
  for (size_t id = 0; id < count_; ++id) {
    size_t i = Hash(Get(static_cast<int>(id))) & (cap - 1);
    while (table_[i] >= 0) i = (i + 1) & (cap - 1);
    table_[i] = static_cast<int>(id);
  }
}

int StateRegistry::Find(const uint64_t* bits) const {
  if (table_.empty()) return -1;
  size_t mask = table_.size() - 1;
  for (size_t i = Hash(bits) & mask; table_[i] >= 0; i = (i + 1) & mask)
    if (SameKey(Get(table_[i]), bits)) return table_[i];
  return -1;
}

int StateRegistry::Insert(const uint64_t* bits, bool* fresh) {
  if ((count_ + 1) * 2 > table_.size()) Grow();
  size_t mask = table_.size() - 1;
  size_t i = Hash(bits) & mask;
  while (table_[i] >= 0) {
    if (SameKey(Get(table_[i]), bits)) {
      if (fresh) *fresh = false;
      return table_[i];
    }
    i = (i + 1) & mask;
  }
  int id = static_cast<int>(count_++);
  data_.insert(data_.end(), bits, bits + words_);
  table_[i] = id;
  if (fresh) *fresh = true;
  return id;
}

// ---------- engine base ----------
SearchEngine::SearchEngine(const Task& task, const SearchOptions& options)
    : task_(task),
      options_(options),
      space_(task),
      heuristic_(task, options.heuristic),
      registry_(space_.words(), space_.basic_mask()),
      scratch_(space_.words()) {}

SearchStatus SearchEngine::initialize() {
  start_ = std::chrono::steady_clock::now();
  // the cpu clock is a system call (microseconds on a virtual machine): read only on the cpu clock
  const bool cpu = options_.time_limit_clock == TimeLimitClock::kThreadCpu;
  start_cpu_s_ = cpu ? ThreadCpuSeconds() : 0;
  initialized_ = true;
  status_ = DoInitialize();
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (cpu) stats_.cpu_seconds = ThreadCpuSeconds() - start_cpu_s_;
  return status_;
}

SearchStatus SearchEngine::step() {
  if (!initialized_) return initialize();
  if (status_ != SearchStatus::IN_PROGRESS) return status_;
  if (TimeUp() || (options_.max_expansions && stats_.expanded >= options_.max_expansions)) {
    status_ = SearchStatus::TIMEOUT;
  } else if (!unsolvability_checked_ && options_.unsolvability_check_after_s >= 0 &&
             Elapsed() >= options_.unsolvability_check_after_s) {
    // a search that runs long may be on an unsolvable task: try a proof once
    unsolvability_checked_ = true;
    ProjectionOptions po;
    po.time_budget_s = options_.unsolvability_check_budget_s;
    const UnsolvabilityProof proof = ProveUnsolvableByProjection(task_, po);
    stats_.projection_seconds = proof.seconds;
    stats_.proved_unsolvable_by_projection = proof.proved;
    status_ = proof.proved ? SearchStatus::FAILED : SearchStatus::IN_PROGRESS;
  } else {
    status_ = DoStep();
  }
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (status_ != SearchStatus::IN_PROGRESS && options_.time_limit_clock == TimeLimitClock::kThreadCpu)
    stats_.cpu_seconds = ThreadCpuSeconds() - start_cpu_s_;
  return status_;
}

SearchStatus SearchEngine::search() {
  if (!initialized_) initialize();
  while (status_ == SearchStatus::IN_PROGRESS) step();
  return status_;
}

double SearchEngine::Elapsed() {
  if (options_.time_limit_clock == TimeLimitClock::kThreadCpu) {
    if ((clock_calls_++ & 15) == 0) cpu_elapsed_s_ = ThreadCpuSeconds() - start_cpu_s_;
    return cpu_elapsed_s_;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool SearchEngine::TimeUp() { return options_.time_limit_s > 0 && Elapsed() > options_.time_limit_s; }

int SearchEngine::plan_cost() const {
  int c = 0;
  for (int o : plan_) c += task_.operators[o].cost;
  return c;
}

std::vector<int> SearchEngine::current_state_facts() const {
  if (current_ < 0) return {};
  return space_.TrueFacts(registry_.Get(current_));
}

int SearchEngine::Register(const uint64_t* bits, bool* fresh) {
  int id = registry_.Insert(bits, fresh);
  if (static_cast<size_t>(id) >= nodes_.size()) nodes_.resize(id + 1);
  return id;
}

int SearchEngine::Evaluate(int state) {
  ++stats_.evaluated;
  int h = heuristic_.Evaluate(registry_.Get(state));
  nodes_[state].h = h;
  relaxed_plan_ = heuristic_.relaxed_plan();
  preferred_ops_ = heuristic_.preferred();
  if (h == RelaxedHeuristic::kDeadEnd) ++stats_.dead_ends;
  return h;
}

void SearchEngine::NoteProgress(int h) {
  progress_ = false;
  if (h < 0) return;
  if (stats_.best_h < 0 || h < stats_.best_h) {
    stats_.best_h = h;
    progress_ = true;
  }
}

void SearchEngine::ExtractPlan(int goal_state) {
  plan_.clear();
  for (int s = goal_state; nodes_[s].parent >= 0; s = nodes_[s].parent) plan_.push_back(nodes_[s].op);
  std::reverse(plan_.begin(), plan_.end());
}

namespace {

// fifo buckets by integer key; the alternation open list of greedy search is two of these. a bucket
// is a vector read from `head`; its consumed front is dropped when it is half the vector
template <typename E>
class BucketQueue {
 public:
  void Push(int key, const E& e) {
    if (static_cast<size_t>(key) >= buckets_.size()) buckets_.resize(key + 1);
    buckets_[key].items.push_back(e);
    min_ = std::min(min_, static_cast<size_t>(key));
    ++size_;
  }
  E Pop() {
    while (buckets_[min_].head == buckets_[min_].items.size()) ++min_;
    Bucket& b = buckets_[min_];
    E e = b.items[b.head++];
    if (b.head == b.items.size()) {
      b.items.clear();
      b.head = 0;
    } else if (b.head > 1024 && b.head * 2 > b.items.size()) {
      b.items.erase(b.items.begin(), b.items.begin() + static_cast<std::ptrdiff_t>(b.head));
      b.head = 0;
    }
    --size_;
    return e;
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  template <typename F>
  void Visit(size_t max, F&& f) const {
    size_t n = 0;
    for (size_t k = min_; k < buckets_.size() && n < max; ++k)
      for (size_t i = buckets_[k].head; i < buckets_[k].items.size(); ++i) {
        if (n++ >= max) return;
        f(static_cast<int>(k), buckets_[k].items[i]);
      }
  }

 private:
  struct Bucket {
    std::vector<E> items;
    size_t head = 0;
  };
  std::vector<Bucket> buckets_;
  size_t min_ = SIZE_MAX;
  size_t size_ = 0;
};

struct GreedyEntry {
  int state;
  int op;
};

// queues (all successors, preferred ones; with landmarks the same two again keyed on the landmark
// count), picked by lowest use count; progress boosts the preferred ones (odd indices)
class Alternation {
 public:
  explicit Alternation(int num_queues = 2) : n_(num_queues) {}
  void Push(int key, GreedyEntry e, bool preferred) {
    queues_[0].Push(key, e);
    if (preferred) queues_[1].Push(key, e);
  }
  void Push(int key, int key2, GreedyEntry e, bool preferred) {
    Push(key, e, preferred);
    queues_[2].Push(key2, e);
    if (preferred) queues_[3].Push(key2, e);
  }
  bool empty() const { return size() == 0; }
  size_t size() const {
    size_t n = 0;
    for (int q = 0; q < n_; ++q) n += queues_[q].size();
    return n;
  }
  GreedyEntry Pop() {
    int q = -1;
    for (int i = 0; i < n_; ++i)
      if (!queues_[i].empty() && (q < 0 || priority_[i] < priority_[q])) q = i;
    ++priority_[q];
    return queues_[q].Pop();
  }
  void Boost(int amount) {
    for (int q = 1; q < n_; q += 2) priority_[q] -= amount;
  }
  std::vector<OpenEntry> Contents(size_t max, bool lazy) const {
    std::vector<OpenEntry> out;
    for (int q = 0; q < n_; ++q) {
      queues_[q].Visit(max, [&](int key, const GreedyEntry& e) {
        if (out.size() >= max) return;
        OpenEntry oe;
        oe.state = e.state;
        oe.op = lazy ? e.op : -1;
        oe.h = key;
        oe.key = key;
        oe.preferred = (q & 1) == 1;
        out.push_back(oe);
      });
    }
    return out;
  }

 private:
  int n_ = 2;
  BucketQueue<GreedyEntry> queues_[4];
  long priority_[4] = {0, 0, 0, 0};
};

class LazyGreedySearch : public SearchEngine {
 public:
  LazyGreedySearch(const Task& task, const SearchOptions& options)
      : SearchEngine(task, options),
        open_(options.landmarks && !options.landmark_count_only ? 4 : 2) {
    if (options.type_based) types_ = std::make_unique<internal::TypeBuckets<GreedyEntry>>(options.type_seed);
    if (options.landmarks) {
      landmarks_ = std::make_unique<LandmarkGraph>(task, space_.TrueFacts(space_.InitialState().data()));
      lm_words_ = landmarks_->words();
    }
  }
  const LandmarkGraph* landmark_graph() const override { return landmarks_.get(); }
  size_t open_list_size() const override { return open_.size() + (types_ ? types_->size() : 0); }
  std::vector<OpenEntry> open_list_contents(size_t max) const override {
    auto out = open_.Contents(max, true);
    for (auto& e : out) e.g = nodes_[e.state].g;
    return out;
  }

 protected:
  SearchStatus DoInitialize() override {
    PackedState s0 = space_.InitialState();
    int id = Register(s0.data(), nullptr);
    current_ = id;
    if (space_.IsGoal(s0.data())) {
      ExtractPlan(id);
      return SearchStatus::SOLVED;
    }
    int h = Evaluate(id);
    current_h_ = h;
    stats_.initial_h = h;
    if (h == RelaxedHeuristic::kDeadEnd) return SearchStatus::FAILED;
    if (landmarks_) {
      accepted_.assign(lm_words_, 0);
      landmarks_->AcceptInitial(s0.data(), accepted_.data());
      current_lm_ = landmarks_->Count(s0.data(), accepted_.data());
    }
    Expand(id, h);
    return open_.empty() ? SearchStatus::FAILED : SearchStatus::IN_PROGRESS;
  }

  SearchStatus DoStep() override {
    for (;;) {
      GreedyEntry e;
      if (types_) {
        if (!PopTyped(&e)) break;
      } else {
        if (open_.empty()) break;
        e = open_.Pop();
      }
      const uint64_t* parent = registry_.Get(e.state);
      space_.ApplyEffects(parent, e.op, scratch_.data());
      ++stats_.generated;
      // a closed successor is skipped before its axioms are evaluated
      int id = registry_.Find(scratch_.data());
      if (id >= 0 && node(id).closed) continue;
      space_.UpdateAxioms(parent, scratch_.data());
      if (id < 0) id = Register(scratch_.data(), nullptr);
      Node& n = node(id);
      if (n.closed) continue;  // reached before; try the next entry
      n.parent = e.state;
      n.op = e.op;
      n.g = node(e.state).g + task_.operators[e.op].cost;
      current_ = id;
      if (space_.IsGoal(scratch_.data())) {
        ExtractPlan(id);
        return SearchStatus::SOLVED;
      }
      int h = Evaluate(id);
      current_h_ = h;
      if (h == RelaxedHeuristic::kDeadEnd) {
        node(id).closed = true;
        return SearchStatus::IN_PROGRESS;
      }
      if (landmarks_) {
        // the accepted landmarks along the path: the parent's, plus those reached here
        if (accepted_.size() < static_cast<size_t>(id + 1) * lm_words_) accepted_.resize(static_cast<size_t>(id + 1) * lm_words_ * 2);
        landmarks_->Accept(&accepted_[static_cast<size_t>(e.state) * lm_words_], scratch_.data(),
                           &accepted_[static_cast<size_t>(id) * lm_words_]);
        current_lm_ = landmarks_->Count(scratch_.data(), &accepted_[static_cast<size_t>(id) * lm_words_]);
      }
      Expand(id, h);
      return SearchStatus::IN_PROGRESS;
    }
    return SearchStatus::FAILED;
  }

 private:
  void Expand(int id, int h) {
    node(id).closed = true;
    ++stats_.expanded;
    NoteProgress(h);
    bool lm_progress = false;
    if (landmarks_ && (best_lm_ < 0 || current_lm_ < best_lm_)) {
      best_lm_ = current_lm_;
      lm_progress = true;
    }
    if ((progress_ || lm_progress) && options_.preferred_operators) open_.Boost(options_.boost);
    space_.ApplicableOperators(registry_.Get(id), applicable_);
    MarkPreferred();
    if (types_) PushTyped(id, h);
    if (!landmarks_) {
      for (int o : applicable_) open_.Push(h, {id, o}, options_.preferred_operators && is_preferred_[o] == stamp_);
      return;
    }
    // operators reaching a landmark not yet accepted are preferred too
    const uint64_t* acc = &accepted_[static_cast<size_t>(id) * lm_words_];
    for (int o : applicable_) {
      const bool pref = options_.preferred_operators && (is_preferred_[o] == stamp_ || landmarks_->AddsUnaccepted(o, acc));
      if (options_.landmark_count_only)
        open_.Push(current_lm_, {id, o}, pref);
      else
        open_.Push(h, current_lm_, {id, o}, pref);
    }
  }

  // type-based exploration, out of the hot path of plain lazy search: every other pop is a random
  // entry of a random (h, g) bucket; false when both lists are empty
  [[gnu::noinline]] bool PopTyped(GreedyEntry* e) {
    if (open_.empty() && types_->empty()) return false;
    const bool random_pick = !types_->empty() && (open_.empty() || (++pops_ & 1) == 0);
    *e = random_pick ? types_->Pop() : open_.Pop();
    return true;
  }
  [[gnu::noinline]] void PushTyped(int id, int h) {
    for (int o : applicable_) types_->Push(landmarks_ ? current_lm_ : h, node(id).g, {id, o});
  }

  void MarkPreferred() {
    if (is_preferred_.size() != task_.operators.size()) is_preferred_.assign(task_.operators.size(), 0);
    ++stamp_;
    for (int o : preferred_ops_) is_preferred_[o] = stamp_;
  }

  Alternation open_;
  std::unique_ptr<internal::TypeBuckets<GreedyEntry>> types_;  // type-based exploration, else null
  uint32_t pops_ = 0;
  std::vector<uint32_t> is_preferred_;
  uint32_t stamp_ = 0;
  // landmark count (lama): the graph, accepted sets per state id, the count of the state evaluated last
  std::unique_ptr<LandmarkGraph> landmarks_;
  int lm_words_ = 0;
  std::vector<uint64_t> accepted_;
  int current_lm_ = 0, best_lm_ = -1;
};

class EagerSearch : public SearchEngine {
 public:
  EagerSearch(const Task& task, const SearchOptions& options) : SearchEngine(task, options) {
    greedy_ = options.algorithm == SearchAlgorithm::kEagerGreedy;
    weight_ = options.algorithm == SearchAlgorithm::kAStar ? 1.0 : options.weight;
  }
  size_t open_list_size() const override { return greedy_ ? greedy_open_.size() : heap_.size(); }
  std::vector<OpenEntry> open_list_contents(size_t max) const override {
    if (greedy_) {
      auto out = greedy_open_.Contents(max, false);
      for (auto& e : out) e.g = nodes_[e.state].g;
      return out;
    }
    std::vector<OpenEntry> out;
    auto copy = heap_;
    while (!copy.empty() && out.size() < max) {
      const HeapEntry& he = copy.top();
      out.push_back({he.state, -1, he.g, he.h, he.f, false});
      copy.pop();
    }
    return out;
  }

 protected:
  SearchStatus DoInitialize() override {
    PackedState s0 = space_.InitialState();
    int id = Register(s0.data(), nullptr);
    current_ = id;
    int h = Evaluate(id);
    current_h_ = h;
    stats_.initial_h = h;
    if (h == RelaxedHeuristic::kDeadEnd) return SearchStatus::FAILED;
    Push(id, 0, h, false);
    return SearchStatus::IN_PROGRESS;
  }

  SearchStatus DoStep() override {
    int id = -1;
    while (id < 0) {
      if (greedy_) {
        if (greedy_open_.empty()) return SearchStatus::FAILED;
        int s = greedy_open_.Pop().state;
        if (!node(s).closed) id = s;
      } else {
        if (heap_.empty()) return SearchStatus::FAILED;
        HeapEntry he = heap_.top();
        heap_.pop();
        if (he.g > node(he.state).g || node(he.state).closed) continue;  // stale
        id = he.state;
      }
    }
    current_ = id;
    current_h_ = node(id).h;
    if (space_.IsGoal(registry_.Get(id))) {
      ExtractPlan(id);
      return SearchStatus::SOLVED;
    }
    node(id).closed = true;
    ++stats_.expanded;
    NoteProgress(node(id).h);
    bool use_pref = greedy_ && options_.preferred_operators;
    if (use_pref) {
      if (progress_) greedy_open_.Boost(options_.boost);
      Evaluate(id);  // again, for its preferred operators
      if (is_preferred_.size() != task_.operators.size()) is_preferred_.assign(task_.operators.size(), 0);
      ++stamp_;
      for (int o : preferred_ops_) is_preferred_[o] = stamp_;
    }
    space_.ApplicableOperators(registry_.Get(id), applicable_);
    std::vector<int> ops = applicable_;
    const int g = node(id).g;
    for (int o : ops) {
      const uint64_t* parent = registry_.Get(id);
      space_.ApplyEffects(parent, o, scratch_.data());
      ++stats_.generated;
      // axioms only for states not seen before
      int s = registry_.Find(scratch_.data());
      const bool fresh = s < 0;
      if (fresh) {
        space_.UpdateAxioms(parent, scratch_.data());
        s = Register(scratch_.data(), nullptr);
      }
      int ng = g + task_.operators[o].cost;
      if (!fresh) {
        Node& n = node(s);
        if (greedy_ || n.h == RelaxedHeuristic::kDeadEnd || ng >= n.g) continue;
        if (n.closed) {
          n.closed = false;
          ++stats_.reopened;
        }
        n.parent = id;
        n.op = o;
        n.g = ng;
        Push(s, ng, n.h, false);
        continue;
      }
      Node& n = node(s);
      n.parent = id;
      n.op = o;
      n.g = ng;
      int h = Evaluate(s);
      if (h == RelaxedHeuristic::kDeadEnd) {
        node(s).closed = true;
        continue;
      }
      Push(s, ng, h, use_pref && is_preferred_[o] == stamp_);
    }
    return SearchStatus::IN_PROGRESS;
  }

 private:
  struct HeapEntry {
    double f;
    int h;
    size_t seq;
    int state;
    int g;
    bool operator<(const HeapEntry& o) const {  // std::priority_queue is a max-heap
      if (f != o.f) return f > o.f;
      if (h != o.h) return h > o.h;
      return seq > o.seq;
    }
  };
  void Push(int s, int g, int h, bool preferred) {
    if (greedy_) {
      greedy_open_.Push(h, {s, -1}, preferred);
    } else {
      heap_.push({g + weight_ * h, h, seq_++, s, g});
    }
  }

  bool greedy_ = true;
  double weight_ = 1;
  Alternation greedy_open_;
  std::priority_queue<HeapEntry> heap_;
  size_t seq_ = 0;
  std::vector<uint32_t> is_preferred_;
  uint32_t stamp_ = 0;
};

// blind breadth-first search: every reachable state once, goal test on generation, no heuristic
class BreadthFirstSearch : public SearchEngine {
 public:
  using SearchEngine::SearchEngine;
  size_t open_list_size() const override { return queue_.size() - head_; }
  std::vector<OpenEntry> open_list_contents(size_t max) const override {
    std::vector<OpenEntry> out;
    for (size_t i = head_; i < queue_.size() && out.size() < max; ++i)
      out.push_back({queue_[i], -1, nodes_[queue_[i]].g, 0, static_cast<double>(nodes_[queue_[i]].g), false});
    return out;
  }

 protected:
  SearchStatus DoInitialize() override {
    PackedState s0 = space_.InitialState();
    int id = Register(s0.data(), nullptr);
    current_ = id;
    current_h_ = 0;
    stats_.initial_h = 0;
    if (space_.IsGoal(s0.data())) {
      ExtractPlan(id);
      return SearchStatus::SOLVED;
    }
    queue_.push_back(id);
    return SearchStatus::IN_PROGRESS;
  }

  SearchStatus DoStep() override {
    if (head_ >= queue_.size()) return SearchStatus::FAILED;
    const int id = queue_[head_++];
    current_ = id;
    node(id).closed = true;
    ++stats_.expanded;
    space_.ApplicableOperators(registry_.Get(id), applicable_);
    const int g = node(id).g;
    for (int o : applicable_) {
      const uint64_t* parent = registry_.Get(id);
      space_.ApplyEffects(parent, o, scratch_.data());
      ++stats_.generated;
      if (registry_.Find(scratch_.data()) >= 0) continue;
      space_.UpdateAxioms(parent, scratch_.data());
      int s = Register(scratch_.data(), nullptr);
      Node& n = node(s);
      n.parent = id;
      n.op = o;
      n.g = g + task_.operators[o].cost;
      if (space_.IsGoal(registry_.Get(s))) {
        current_ = s;
        ExtractPlan(s);
        return SearchStatus::SOLVED;
      }
      queue_.push_back(s);
    }
    // the queue front is dropped in chunks so it does not grow without bound
    if (head_ > 4096 && head_ * 2 > queue_.size()) {
      queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
    return SearchStatus::IN_PROGRESS;
  }

 private:
  std::vector<int> queue_;
  size_t head_ = 0;
};

// several searches on one task in turns of a few cpu tenths of a second each; the first that solves the
// task or proves it unsolvable (every engine here is complete, and dead ends are real) ends the search.
// time and expansion limits apply to the whole; introspection shows the search whose turn it is
class PortfolioSearch : public SearchEngine {
 public:
  PortfolioSearch(const Task& task, const SearchOptions& options) : SearchEngine(task, options) {
    // with axioms (miconic, psr): lazy-ff-restart and lazy-add. landmarks ignore the negative bodies and
    // say little there; h_add and restarts get out of the dead-end regions lazy-ff walks into.
    // without axioms (plain strips-like tasks, depot) the landmark count is informative: lazy-ff-restart,
    // lazy-lm, and lazy-lm-ff-type (landmark alternation with type-based exploration, half turns, solves
    // depot p12). chosen from single-search sweeps (docs/benchmarks/pddl.md)
    std::vector<std::pair<const char*, double>> members = {{"lazy-ff-restart", 1}, {"lazy-add", 1}};
    if (task.axioms.empty()) members = {{"lazy-ff-restart", 1}, {"lazy-lm", 1}, {"lazy-lm-ff-type", 0.5}};
    for (const auto& [name, weight] : members) {
      SearchOptions o = SearchOptionsByName(name);
      o.time_limit_s = 0;
      o.max_expansions = 0;
      o.unsolvability_check_after_s = -1;
      parts_.push_back(MakeSearch(task, o));
      weights_.push_back(weight);
    }
  }
  size_t open_list_size() const override { return parts_[active_]->open_list_size(); }
  std::vector<OpenEntry> open_list_contents(size_t max) const override {
    return parts_[active_]->open_list_contents(max);
  }
  std::vector<int> current_state_facts() const override { return parts_[active_]->current_state_facts(); }

 protected:
  SearchStatus DoInitialize() override {
    for (active_ = 0; active_ < parts_.size(); ++active_) {
      SearchStatus s = parts_[active_]->initialize();
      if (s != SearchStatus::IN_PROGRESS) return Finish(s);
    }
    active_ = 0;
    Mirror();
    turn_start_s_ = ThreadCpuSeconds();
    return SearchStatus::IN_PROGRESS;
  }

  SearchStatus DoStep() override {
    SearchStatus s = parts_[active_]->step();
    if (s != SearchStatus::IN_PROGRESS) return Finish(s);
    Mirror();
    if ((++steps_ & 7) == 0) {
      const double now = ThreadCpuSeconds();
      if (now - turn_start_s_ >= weights_[active_] * options_.portfolio_slice_s) {
        active_ = (active_ + 1) % parts_.size();
        turn_start_s_ = now;
      }
    }
    return SearchStatus::IN_PROGRESS;
  }

 private:
  SearchStatus Finish(SearchStatus s) {
    Mirror();
    if (s == SearchStatus::SOLVED) plan_ = parts_[active_]->plan();
    return s;
  }
  // the statistics summed over the searches; the state and relaxed plan of the active one
  void Mirror() {
    const SearchEngine& a = *parts_[active_];
    current_ = a.current_state_id();
    current_h_ = a.current_h();
    relaxed_plan_ = a.current_relaxed_plan();
    preferred_ops_ = a.current_preferred();
    SearchStatistics sum;
    sum.initial_h = parts_[0]->statistics().initial_h;
    sum.proved_unsolvable_by_projection = stats_.proved_unsolvable_by_projection;
    sum.projection_seconds = stats_.projection_seconds;
    for (const auto& p : parts_) AddCounts(sum, p->statistics());
    sum.seconds = stats_.seconds;
    sum.cpu_seconds = stats_.cpu_seconds;
    stats_ = sum;
  }

  std::vector<std::unique_ptr<SearchEngine>> parts_;
  std::vector<double> weights_;  // turn length in slices per search
  size_t active_ = 0;
  double turn_start_s_ = 0;
  uint32_t steps_ = 0;
};

}  // namespace

std::unique_ptr<SearchEngine> MakeSearch(const Task& task, const SearchOptions& options) {
  if (options.algorithm == SearchAlgorithm::kLazyGreedy) {
    if (options.restart_after_expansions > 0) return internal::MakeRestartingSearch(task, options);
    return std::make_unique<LazyGreedySearch>(task, options);
  }
  if (options.algorithm == SearchAlgorithm::kBreadthFirst) return std::make_unique<BreadthFirstSearch>(task, options);
  if (options.algorithm == SearchAlgorithm::kPortfolio) return std::make_unique<PortfolioSearch>(task, options);
  if (options.algorithm == SearchAlgorithm::kEnforcedHillClimbing)
    return internal::MakeEnforcedHillClimbing(task, options, true);
  return std::make_unique<EagerSearch>(task, options);
}

}  // namespace pushtamp::pddl
