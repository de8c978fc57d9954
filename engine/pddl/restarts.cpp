#include "engine/pddl/restarts.h"

#include <algorithm>
#include <numeric>
#include <random>

namespace pushtamp::pddl::internal {
namespace {

class RestartingSearch : public SearchEngine {
 public:
  RestartingSearch(const Task& task, const SearchOptions& options)
      : SearchEngine(task, options), rng_(options.restart_seed), budget_(static_cast<double>(options.restart_after_expansions)) {}

  size_t open_list_size() const override { return run_ ? run_->open_list_size() : 0; }
  std::vector<OpenEntry> open_list_contents(size_t max) const override {
    if (!run_) return {};
    std::vector<OpenEntry> out = run_->open_list_contents(max);
    for (OpenEntry& e : out)
      if (e.op >= 0) e.op = order_[e.op];
    return out;
  }
  std::vector<int> current_state_facts() const override { return run_ ? run_->current_state_facts() : std::vector<int>{}; }

 protected:
  SearchStatus DoInitialize() override {
    order_.resize(task_.operators.size());
    std::iota(order_.begin(), order_.end(), 0);
    return StartRun();
  }

  SearchStatus DoStep() override {
    const SearchStatus s = run_->step();
    Mirror();
    if (s != SearchStatus::IN_PROGRESS) return Finish(s);
    const SearchStatistics& rs = run_->statistics();
    if (rs.best_h >= 0 && (run_best_h_ < 0 || rs.best_h < run_best_h_)) {
      run_best_h_ = rs.best_h;
      last_progress_ = rs.expanded;
    }
    if (static_cast<double>(rs.expanded - last_progress_) <= budget_) return SearchStatus::IN_PROGRESS;
    // stagnated: start over with a new operator order and a bigger budget
    AddCounts(done_, rs);
    ++restarts_;
    budget_ *= options_.restart_growth;
    std::shuffle(order_.begin(), order_.end(), rng_);
    return StartRun();
  }

 private:
  // a fresh lazy greedy run on a copy of the task with its operators in order_ (run operator i is task
  // operator order_[i])
  SearchStatus StartRun() {
    run_.reset();
    run_task_ = std::make_unique<Task>(task_);
    // permute the copy's operators in place (moved, not copied a second time)
    std::vector<Operator> ops = std::move(run_task_->operators);
    run_task_->operators.clear();
    run_task_->operators.reserve(ops.size());
    for (int o : order_) run_task_->operators.push_back(std::move(ops[o]));
    run_task_->BuildIndex();
    SearchOptions o = options_;
    o.restart_after_expansions = 0;
    o.time_limit_s = 0;
    o.max_expansions = 0;
    o.unsolvability_check_after_s = -1;
    run_ = MakeSearch(*run_task_, o);
    run_best_h_ = -1;
    last_progress_ = 0;
    const SearchStatus s = run_->initialize();
    Mirror();
    return s == SearchStatus::IN_PROGRESS ? s : Finish(s);
  }
  SearchStatus Finish(SearchStatus s) {
    if (s == SearchStatus::SOLVED) {
      plan_.clear();
      for (int o : run_->plan()) plan_.push_back(order_[o]);
    }
    return s;
  }
  // statistics of the finished runs plus the current one; the state and relaxed plan of the current one
  void Mirror() {
    SearchStatistics sum = done_;
    AddCounts(sum, run_->statistics());
    sum.initial_h = restarts_ == 0 ? run_->statistics().initial_h : stats_.initial_h;
    sum.restarts = restarts_;
    sum.proved_unsolvable_by_projection = stats_.proved_unsolvable_by_projection;
    sum.projection_seconds = stats_.projection_seconds;
    sum.seconds = stats_.seconds;
    sum.cpu_seconds = stats_.cpu_seconds;
    stats_ = sum;
    current_ = run_->current_state_id();
    current_h_ = run_->current_h();
    relaxed_plan_.clear();
    for (int o : run_->current_relaxed_plan()) relaxed_plan_.push_back(order_[o]);
    preferred_ops_.clear();
    for (int o : run_->current_preferred()) preferred_ops_.push_back(order_[o]);
  }

  std::mt19937_64 rng_;
  double budget_;
  std::vector<int> order_;
  std::unique_ptr<Task> run_task_;
  std::unique_ptr<SearchEngine> run_;
  SearchStatistics done_;
  size_t restarts_ = 0;
  int run_best_h_ = -1;
  size_t last_progress_ = 0;
};

}  // namespace

std::unique_ptr<SearchEngine> MakeRestartingSearch(const Task& task, const SearchOptions& options) {
  return std::make_unique<RestartingSearch>(task, options);
}

}  // namespace pushtamp::pddl::internal
