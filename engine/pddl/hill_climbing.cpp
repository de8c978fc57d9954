#include "engine/pddl/hill_climbing.h"

#include <algorithm>

namespace pushtamp::pddl::internal {
namespace {

class EnforcedHillClimbing : public SearchEngine {
 public:
  EnforcedHillClimbing(const Task& task, const SearchOptions& options, bool fallback)
      : SearchEngine(task, options), fallback_allowed_(fallback) {}

  size_t open_list_size() const override {
    return fallback_ ? fallback_->open_list_size() : queue_.size() - head_;
  }
  std::vector<OpenEntry> open_list_contents(size_t max) const override {
    if (fallback_) return fallback_->open_list_contents(max);
    std::vector<OpenEntry> out;
    // g is the depth below the breadth-first search's root
    for (size_t i = head_; i < queue_.size() && out.size() < max; ++i) {
      const Entry& e = queue_[i];
      out.push_back({e.state, -1, e.depth, e.h, static_cast<double>(e.depth), !all_operators_});
    }
    return out;
  }
  std::vector<int> current_state_facts() const override {
    return fallback_ ? fallback_->current_state_facts() : SearchEngine::current_state_facts();
  }
  bool gave_up() const override { return gave_up_; }

 protected:
  SearchStatus DoInitialize() override {
    PackedState s0 = space_.InitialState();
    int id = Register(s0.data(), nullptr);
    current_ = id;
    if (space_.IsGoal(s0.data())) return SearchStatus::SOLVED;
    int h = Evaluate(id);
    current_h_ = h;
    stats_.initial_h = h;
    if (h == RelaxedHeuristic::kDeadEnd) return SearchStatus::FAILED;  // heuristic dead ends are real
    NoteProgress(h);
    StartBreadthFirst(id, h, false);
    return SearchStatus::IN_PROGRESS;
  }

  SearchStatus DoStep() override {
    if (fallback_) return StepFallback();
    if (head_ >= queue_.size()) {
      // no better state reachable over helpful operators: retry over all, then give up
      if (!all_operators_) {
        StartBreadthFirst(root_, root_h_, true);
        return SearchStatus::IN_PROGRESS;
      }
      if (!fallback_allowed_) {
        gave_up_ = true;
        return SearchStatus::FAILED;
      }
      SearchOptions o = options_;
      o.algorithm = SearchAlgorithm::kLazyGreedy;
      o.time_limit_s = 0;
      o.max_expansions = 0;
      o.unsolvability_check_after_s = -1;
      fallback_ = MakeSearch(task_, o);
      own_stats_ = stats_;
      const SearchStatus s = fallback_->initialize();
      return s == SearchStatus::IN_PROGRESS ? s : FinishFallback(s);
    }
    const Entry e = queue_[head_++];
    current_ = e.state;
    current_h_ = e.h;
    ++stats_.expanded;
    space_.ApplicableOperators(registry_.Get(e.state), applicable_);
    if (!all_operators_) {
      // helpful operators only: the preferred ones stored with the entry
      ++stamp_;
      for (int i = e.pref_begin; i < e.pref_end; ++i) mark_op_[preferred_store_[i]] = stamp_;
      std::erase_if(applicable_, [&](int o) { return mark_op_[o] != stamp_; });
    }
    const std::vector<int> ops = applicable_;
    for (int o : ops) {
      const uint64_t* parent = registry_.Get(e.state);
      space_.ApplyEffects(parent, o, scratch_.data());
      ++stats_.generated;
      int s = registry_.Find(scratch_.data());
      if (s >= 0 && Seen(s)) continue;
      if (s < 0) {
        space_.UpdateAxioms(parent, scratch_.data());
        s = Register(scratch_.data(), nullptr);
      }
      MarkSeen(s, e.state, o);
      if (space_.IsGoal(registry_.Get(s))) {
        current_ = s;
        Commit(s);
        plan_ = path_;
        return SearchStatus::SOLVED;
      }
      // evaluated again even if an earlier breadth-first search did: its preferred operators are needed
      const int h = Evaluate(s);
      if (h == RelaxedHeuristic::kDeadEnd) continue;
      if (h < root_h_) {
        // a better state: commit the path to it and climb from there
        current_ = s;
        current_h_ = h;
        NoteProgress(h);
        Commit(s);
        StartBreadthFirst(s, h, false);
        return SearchStatus::IN_PROGRESS;
      }
      Push(s, e.depth + 1, h);
    }
    return SearchStatus::IN_PROGRESS;
  }

 private:
  struct Entry {
    int state;
    int depth;
    int h;
    int pref_begin, pref_end;  // its preferred operators in preferred_store_
  };

  // a fresh breadth-first search from root; root was the state evaluated last (its preferred operators)
  void StartBreadthFirst(int root, int h, bool all_operators) {
    root_ = root;
    root_h_ = h;
    all_operators_ = all_operators;
    queue_.clear();
    head_ = 0;
    preferred_store_.clear();
    ++bfs_stamp_;
    if (mark_op_.size() != task_.operators.size()) mark_op_.assign(task_.operators.size(), 0);
    MarkSeen(root, -1, -1);
    Push(root, 0, h);
  }

  void Push(int s, int depth, int h) {
    const int begin = static_cast<int>(preferred_store_.size());
    if (!all_operators_) preferred_store_.insert(preferred_store_.end(), preferred_ops_.begin(), preferred_ops_.end());
    queue_.push_back({s, depth, h, begin, static_cast<int>(preferred_store_.size())});
  }

  bool Seen(int s) const { return static_cast<size_t>(s) < seen_.size() && seen_[s] == bfs_stamp_; }
  void MarkSeen(int s, int parent, int op) {
    if (seen_.size() <= static_cast<size_t>(s)) {
      seen_.resize(s + 1, 0);
      bfs_parent_.resize(s + 1, -1);
      bfs_op_.resize(s + 1, -1);
    }
    seen_[s] = bfs_stamp_;
    bfs_parent_[s] = parent;
    bfs_op_[s] = op;
  }

  // append the operators from root_ to s (this breadth-first search's tree) to the committed path
  void Commit(int s) {
    std::vector<int> ops;
    for (int t = s; t != root_; t = bfs_parent_[t]) ops.push_back(bfs_op_[t]);
    path_.insert(path_.end(), ops.rbegin(), ops.rend());
  }

  SearchStatus StepFallback() {
    const SearchStatus s = fallback_->step();
    return s == SearchStatus::IN_PROGRESS ? Mirror(s) : FinishFallback(s);
  }
  // the fallback's state and relaxed plan; statistics are hill-climbing's plus the fallback's
  SearchStatus Mirror(SearchStatus s) {
    const SearchStatistics& f = fallback_->statistics();
    stats_.expanded = own_stats_.expanded + f.expanded;
    stats_.generated = own_stats_.generated + f.generated;
    stats_.evaluated = own_stats_.evaluated + f.evaluated;
    stats_.dead_ends = own_stats_.dead_ends + f.dead_ends;
    current_ = fallback_->current_state_id();
    current_h_ = fallback_->current_h();
    relaxed_plan_ = fallback_->current_relaxed_plan();
    preferred_ops_ = fallback_->current_preferred();
    return s;
  }
  SearchStatus FinishFallback(SearchStatus s) {
    Mirror(s);
    if (s == SearchStatus::SOLVED) plan_ = fallback_->plan();
    return s;
  }

  bool fallback_allowed_ = true;
  bool gave_up_ = false;
  std::unique_ptr<SearchEngine> fallback_;
  SearchStatistics own_stats_;  // hill-climbing's own, when the fallback took over
  int root_ = -1, root_h_ = 0;
  bool all_operators_ = false;
  std::vector<Entry> queue_;
  size_t head_ = 0;
  std::vector<int> preferred_store_;
  std::vector<uint32_t> seen_, mark_op_;
  std::vector<int> bfs_parent_, bfs_op_;
  uint32_t bfs_stamp_ = 0, stamp_ = 0;
  std::vector<int> path_;  // operators from the initial state to root_
};

}  // namespace

std::unique_ptr<SearchEngine> MakeEnforcedHillClimbing(const Task& task, const SearchOptions& options,
                                                        bool fallback) {
  return std::make_unique<EnforcedHillClimbing>(task, options, fallback);
}

}  // namespace pushtamp::pddl::internal
