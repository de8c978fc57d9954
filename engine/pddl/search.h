#pragma once

// heuristic search over a grounded task, as stepping objects (fast downward style):
// initialize() then step() until it returns SOLVED, FAILED or TIMEOUT; search() only loops step().
// between steps a ui can read the open list, the state expanded last and its relaxed plan.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/common/step_status.h"
#include "engine/pddl/heuristic.h"
#include "engine/pddl/state_space.h"
#include "engine/pddl/task.h"

namespace pushtamp::pddl {

class LandmarkGraph;

using SearchStatus = StepStatus;
using pushtamp::ToString;

enum class SearchAlgorithm {
  kLazyGreedy,     // lazy gbfs: successors queued with the parent's h, evaluated when popped
  kEagerGreedy,    // eager gbfs: successors evaluated when generated
  kWeightedAStar,  // eager, f = g + w * h, reopens closed states
  kAStar,          // eager, f = g + h, reopens closed states
  kBreadthFirst,   // blind, with duplicate detection: exhausts the reachable states (proves unsolvability)
  kPortfolio,      // lazy-ff, lazy-add and eager-ff side by side, in turns of portfolio_slice_s cpu seconds
  kEnforcedHillClimbing,  // ff's enforced hill-climbing over helpful operators, lazy gbfs when it gets stuck
};

// which clock a time limit reads: wall (steady) time, or the cpu time of the calling thread, which
// does not run while the thread waits for a core (fair on a loaded machine)
enum class TimeLimitClock { kWall, kThreadCpu };

// cpu seconds used by the calling thread so far
double ThreadCpuSeconds();

struct SearchOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::kLazyGreedy;
  HeuristicKind heuristic = HeuristicKind::kFF;
  bool preferred_operators = true;  // greedy searches only
  int boost = 1000;                 // preferred-queue boost on progress (lazy and eager greedy)
  double weight = 5;                // weighted a*
  double time_limit_s = 0;          // 0: none
  TimeLimitClock time_limit_clock = TimeLimitClock::kWall;
  size_t max_expansions = 0;        // 0: none
  // once the search has run this long (on its clock), try once to prove the task unsolvable by
  // projection (projection.h), with this budget in cpu seconds; < 0: never (the default)
  double unsolvability_check_after_s = -1;
  double unsolvability_check_budget_s = 2;
  double portfolio_slice_s = 0.2;  // portfolio: cpu seconds per turn
  // lazy greedy only: alternate h_FF with the landmark count (lama), operators reaching an unaccepted
  // landmark preferred too
  bool landmarks = false;
  // with landmarks: the open list is keyed on the landmark count alone (h_FF still gives preferred
  // operators and dead ends)
  bool landmark_count_only = false;
  // lazy greedy only: every other pop takes a random entry of a random (h, g) bucket (type-based
  // exploration), seeded with type_seed
  bool type_based = false;
  uint64_t type_seed = 1;
  // lazy greedy only: start over with the operators in a new random order (seeded with restart_seed)
  // after this many expansions without a better h, each budget restart_growth times the last; 0: never
  // (restarts.h)
  size_t restart_after_expansions = 0;
  double restart_growth = 1.5;
  uint64_t restart_seed = 1;
};

// "lazy-ff", "eager-ff", "lazy-add", "eager-add", "wastar" (w=5, h_FF), "astar" (h_max), "bfs" (blind),
// "portfolio" (lazy-ff, lazy-add and eager-ff in turns; the first to finish decides), "ehc" (enforced
// hill-climbing with h_FF and helpful operators, lazy-ff once stuck), "lazy-lm-ff" (lazy-ff alternating
// with the landmark count), "lazy-lm" (lazy greedy on the landmark count, h_FF for preferred operators),
// "lazy-ff-type" and "lazy-lm-type" (lazy-ff and lazy-lm alternating with type-based exploration),
// "lazy-ff-restart" (lazy-ff that starts over in a new operator order when it stagnates)
SearchOptions SearchOptionsByName(const std::string& name);

struct SearchStatistics {
  size_t expanded = 0;
  size_t generated = 0;
  size_t evaluated = 0;
  size_t reopened = 0;
  size_t dead_ends = 0;
  size_t restarts = 0;  // runs started over (restarting search)
  int initial_h = -1;
  int best_h = -1;
  bool proved_unsolvable_by_projection = false;  // FAILED because a projection has no plan
  double projection_seconds = 0;                 // cpu spent on that check
  double seconds = 0;      // wall
  double cpu_seconds = 0;  // thread cpu when the limit is on that clock (else 0), set when the search ends
};

// adds part's counters (expanded, generated, evaluated, reopened, dead ends, restarts) to sum and keeps
// the lower best h: statistics of a search made of several
void AddCounts(SearchStatistics& sum, const SearchStatistics& part);

// interned packed states with per-state search bookkeeping. states are hashed and compared on the
// bits of key_mask only (the basic facts: derived facts follow from them), so a successor can be looked
// up before its axioms are evaluated; an empty mask means every bit
class StateRegistry {
 public:
  explicit StateRegistry(int words, std::vector<uint64_t> key_mask = {});
  // id of the state, inserting it if new; `fresh` tells which
  int Insert(const uint64_t* bits, bool* fresh);
  // id of a registered state with the same key bits, or -1
  int Find(const uint64_t* bits) const;
  const uint64_t* Get(int id) const { return data_.data() + static_cast<size_t>(id) * words_; }
  size_t size() const { return count_; }

 private:
  size_t Hash(const uint64_t* bits) const;
  bool SameKey(const uint64_t* a, const uint64_t* b) const;
  void Grow();
  int words_;
  std::vector<uint64_t> mask_;
  size_t count_ = 0;
  std::vector<uint64_t> data_;
  std::vector<int> table_;
};

struct OpenEntry {
  int state = -1;     // the state (eager) or the parent state (lazy)
  int op = -1;        // lazy: the operator still to apply to the parent; -1 otherwise
  int g = 0;
  int h = 0;
  double key = 0;     // the priority the entry sits under
  bool preferred = false;
};

class SearchEngine {
 public:
  SearchEngine(const Task& task, const SearchOptions& options);
  virtual ~SearchEngine() = default;
  SearchEngine(const SearchEngine&) = delete;
  SearchEngine& operator=(const SearchEngine&) = delete;

  SearchStatus initialize();
  SearchStatus step();
  SearchStatus search();  // initialize() if needed, then step() until not IN_PROGRESS

  SearchStatus status() const { return status_; }
  const SearchStatistics& statistics() const { return stats_; }
  // operator ids of the plan found (SOLVED only) and its cost
  const std::vector<int>& plan() const { return plan_; }
  int plan_cost() const;

  // introspection between steps
  virtual size_t open_list_size() const = 0;
  // up to max entries, best first per queue (for lazy/greedy: the main queue, then the preferred one)
  virtual std::vector<OpenEntry> open_list_contents(size_t max) const = 0;
  // the state expanded (or evaluated, for lazy search) last; -1 before initialize()
  int current_state_id() const { return current_; }
  virtual std::vector<int> current_state_facts() const;
  // FAILED because an incomplete search got stuck, not because the task is unsolvable
  virtual bool gave_up() const { return false; }
  // the landmark graph of a search that counts landmarks, else null
  virtual const LandmarkGraph* landmark_graph() const { return nullptr; }
  int current_h() const { return current_h_; }
  // operators of the relaxed plan of the state evaluated last, and its preferred operators
  const std::vector<int>& current_relaxed_plan() const { return relaxed_plan_; }
  const std::vector<int>& current_preferred() const { return preferred_ops_; }
  const StateSpace& state_space() const { return space_; }
  const StateRegistry& registry() const { return registry_; }
  const Task& task() const { return task_; }

 protected:
  virtual SearchStatus DoInitialize() = 0;
  virtual SearchStatus DoStep() = 0;

  struct Node {
    int parent = -1;
    int op = -1;
    int g = 0;
    int h = -2;  // -2: not evaluated; RelaxedHeuristic::kDeadEnd: dead end
    bool closed = false;
  };
  // evaluate h of a registered state and remember its relaxed plan and preferred operators
  int Evaluate(int state);
  int Register(const uint64_t* bits, bool* fresh);
  Node& node(int id) { return nodes_[id]; }
  void ExtractPlan(int goal_state);
  bool TimeUp();
  double Elapsed();  // on the time limit's clock; the cpu clock is read every 16th call (a system call)
  void NoteProgress(int h);

  const Task& task_;
  SearchOptions options_;
  StateSpace space_;
  RelaxedHeuristic heuristic_;
  StateRegistry registry_;
  std::vector<Node> nodes_;
  SearchStatistics stats_;
  SearchStatus status_ = SearchStatus::IN_PROGRESS;
  bool initialized_ = false;
  std::vector<int> plan_;
  int current_ = -1;
  int current_h_ = -1;
  std::vector<int> relaxed_plan_, preferred_ops_;
  std::vector<int> applicable_;
  PackedState scratch_;
  bool progress_ = false;  // set by NoteProgress when best_h improved
  std::chrono::steady_clock::time_point start_;
  double start_cpu_s_ = 0;
  double cpu_elapsed_s_ = 0;
  uint32_t clock_calls_ = 0;
  bool unsolvability_checked_ = false;
};

std::unique_ptr<SearchEngine> MakeSearch(const Task& task, const SearchOptions& options);

}  // namespace pushtamp::pddl
