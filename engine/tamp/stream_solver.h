#pragma once

// the pddlstream algorithms over a domain, a stream file and bound generators (Garrett et al.,
// icaps 2020): adaptive (optimistic instantiation with complexity levels, optimistic planning,
// stream-plan extraction, a queue of skeleton bindings, search/sample time split) and incremental.
// both are stepping objects: initialize(), then step() until SOLVED, FAILED or TIMEOUT.
#include <chrono>
#include <map>
#include <memory>
#include <queue>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/common/step_status.h"
#include "engine/pddl/ast.h"
#include "engine/pddl/search.h"
#include "engine/tamp/stream.h"
#include "engine/tamp/tamp_config.h"

namespace pushtamp::tamp {

using Status = StepStatus;
using pushtamp::ToString;


struct AlgorithmOptions {
  Algorithm algorithm = Algorithm::kAdaptive;
  // a wall-clock cap: a solve that reaches it ends TIMEOUT with Statistics::wall_capped set (a
  // verdict the clock decided: callers that need a reproducible verdict count and report those)
  double time_limit_s = 20.0;
  // a counted budget (0: none): a solve whose search + sample work reaches it ends TIMEOUT with
  // Statistics::work_capped set, at the same point of the solve on any machine and load
  double work_limit = 0.0;
  // adaptive: search again once sampling did this many times the work of searching; work is
  // counted, not timed (StreamImpl::work per stream call, one unit per grounded operator and per
  // evaluated search state), so the order of searches and samples is the same at any load
  double search_sample_ratio = 1.0;
  int initial_complexity = 0;        // adaptive: the first complexity limit
  std::vector<std::string> eager_streams;  // evaluated as soon as their inputs are real (cheap tests)
  // adaptive: a test whose certified fact the domain only reads negated, next to the test's domain
  // facts, is planned with over its failures (pddlstream's negated streams): the planner gets a
  // fact "(not-P ...)" per failed instance instead of a "(P ...)" per passed or optimistic one
  bool negate_tests = true;
  pddl::SearchOptions search = pddl::SearchOptionsByName("lazy-ff");
};

struct Statistics {
  int iterations = 0;        // step() calls
  int searches = 0;          // optimistic (or real) planner calls
  int failed_searches = 0;
  int skeletons = 0;
  int bindings_processed = 0;
  int stream_calls = 0;
  std::map<std::string, int> calls_by_stream;
  int complexity_limit = 0;
  int instances = 0;
  int real_facts = 0;
  int last_problem_facts = 0;  // init facts of the last pddl problem
  double search_s = 0, sample_s = 0, total_s = 0;
  double search_work = 0, sample_work = 0;  // what the search/sample split weighs (AlgorithmOptions)
  bool work_capped = false;  // TIMEOUT because the counted work reached AlgorithmOptions::work_limit
  bool wall_capped = false;  // TIMEOUT because the wall clock reached AlgorithmOptions::time_limit_s
};

// an object known to the solver: a real value, or an optimistic placeholder for a stream output
struct Object {
  std::string name;
  ValuePtr value;     // null for optimistic objects and for the problem's own constants
  bool optimistic = false;
  int producer = -1;  // the stream instance an optimistic object stands for
};

// a fact over object ids
struct GFact {
  std::string predicate;
  std::vector<int> args;
};

// one plan step over object ids
struct GAction {
  std::string action;
  std::vector<int> args;
};

// the problem: objects with values, initial facts (static and fluent) and a goal, all by name
struct StreamProblem {
  std::vector<std::pair<std::string, ValuePtr>> objects;
  std::vector<pddl::Atom> init;
  pddl::Condition goal;
};

class StreamSolver {
 public:
  StreamSolver(const pddl::Domain& domain, const StreamFile& streams, const StreamRegistry& registry,
               const StreamProblem& problem, const AlgorithmOptions& options);

  Status initialize();
  Status step();
  Status solve();  // initialize() if needed, then step() until done

  Status status() const { return status_; }
  const Statistics& statistics() const { return stats_; }
  // SOLVED: the plan over real objects
  const std::vector<GAction>& plan() const { return plan_; }
  const Object& object(int id) const { return objects_[id]; }
  int num_objects() const { return static_cast<int>(objects_.size()); }

  // introspection between steps (the workstation shows these)
  std::vector<std::string> optimistic_plan() const;   // the last skeleton's actions, "(pick b0 #p1 ...)"
  std::vector<std::string> stream_plan() const;       // its stream instances in evaluation order
  std::vector<std::string> bindings() const;          // "#o3 -> p7" of the binding processed last
  size_t queue_size() const { return queue_.size(); }
  std::string FormatAction(const GAction& a) const;

 private:
  struct Instance {
    int stream = -1;
    std::vector<int> inputs;
    std::vector<int> opt_outputs;  // optimistic objects for its outputs (made once)
    std::unique_ptr<Generator> gen;
    int calls = 0;
    bool exhausted = false;
    std::vector<std::vector<int>> results;  // real output ids per result
  };
  struct FactInfo {
    GFact fact;
    bool real = false;
    bool negated = false;  // certified by a negated test: not given to the planner
    int complexity = 0;
    int producer = -1;
  };
  struct Skeleton {
    std::vector<GAction> actions;
    std::vector<int> stream_plan;  // instance ids
  };
  struct Binding {
    int skeleton = -1;
    int index = 0;
    std::map<int, int> mapping;  // optimistic object -> real object
    size_t consumed = 0;         // results of the current instance already turned into children
    int visits = 0;
    long long order = 0;
    bool fresh_call_done = false;  // the current instance was asked for a result of its own
  };
  struct BindingLess {
    bool operator()(const Binding& a, const Binding& b) const;
  };

  // how conditions are evaluated: over real facts only, or real and optimistic ones, recording
  // the producers of the optimistic facts whose truth was used
  struct Eval {
    bool use_opt = false;
    std::set<int>* needed = nullptr;
    // negated tests assumed to pass: (stream, inputs), their instances made by the caller
    std::set<std::pair<int, std::vector<int>>>* needed_tests = nullptr;
    const std::unordered_map<std::string, GFact>* state = nullptr;
  };
  // a negated test stream: its certified predicate and where each of its args comes from
  struct Negated {
    int stream = -1;
    std::vector<int> input_of_arg;  // certified arg j is input input_of_arg[j]
  };

  static std::string Key(const std::string& predicate, const std::vector<int>& args);
  // which test streams are negated (see AlgorithmOptions::negate_tests), and the planner's domain
  // with "(not (P ...))" of each rewritten to "(not-P ...)"
  void SetUpNegatedTests(const pddl::Condition& goal);
  // a negated test's inputs from its certified fact's args
  std::vector<int> NegatedInputs(const Negated& n, const std::vector<int>& args) const;
  int AddObject(const std::string& name, ValuePtr value, bool optimistic, int producer);
  int InstanceOf(int stream, const std::vector<int>& inputs);
  void AddRealFact(const GFact& f);
  // call an instance once (real inputs); returns the number of new results
  int Evaluate(int instance);
  // how many real (and optimistic) facts each domain predicate of a stream has
  std::vector<size_t> DomainSizes(int stream, bool optimistic) const;
  // input tuples whose domain facts hold (real, or also optimistic), with their complexity
  std::vector<std::pair<std::vector<int>, int>> Candidates(int stream, bool optimistic) const;
  // optimistic facts of every unexhausted instance up to the complexity limit (eager streams are
  // evaluated on the way); returns whether the limit left something out
  bool Instantiate(int limit);
  // plan over real + optimistic facts; false when the planner finds nothing
  bool Plan(std::vector<GAction>* out);
  std::vector<int> ExtractStreamPlan(const std::vector<GAction>& actions);
  // the plan over real objects is valid on the real facts alone
  bool ValidateReal(const std::vector<GAction>& actions) const;
  bool Simulate(const std::vector<GAction>& actions, const Eval& ev) const;
  bool Holds(const pddl::Condition& c, const std::map<std::string, int>& subst, const Eval& ev) const;
  bool ExistsHolds(const std::vector<pddl::TypedName>& vars, const pddl::Condition& body,
                   std::map<std::string, int> subst, const Eval& ev) const;
  bool Lookup(const std::string& predicate, const std::vector<int>& args, const Eval& ev) const;
  int Resolve(const std::string& term, const std::map<std::string, int>& subst) const;
  const pddl::Action& FindAction(const std::string& name) const;
  void Apply(const pddl::Effect& e, const std::map<std::string, int>& subst,
             std::unordered_map<std::string, GFact>& state, bool adds) const;
  Status ProcessBinding();
  Status AdaptiveStep();
  Status IncrementalStep();
  bool TimeUp() const;
  bool WorkUp() const;
  double Elapsed() const;

  const pddl::Domain& domain_;
  const StreamFile& streams_;
  const StreamRegistry& registry_;
  AlgorithmOptions options_;
  std::set<std::string> certified_predicates_, fluent_predicates_;
  std::vector<bool> eager_;
  std::vector<int> cost_class_;                       // per stream, from the registry
  std::vector<double> work_;                          // per stream: the work of one call
  std::vector<std::vector<size_t>> negated_joined_at_;  // DomainSizes at a negated test's last join
  std::vector<bool> negated_;                         // per stream
  std::unordered_map<std::string, Negated> negated_by_predicate_;
  pddl::Domain plan_domain_;                          // what the planner sees (negated tests rewritten)
  std::vector<GFact> negated_failures_;               // "(not-P ...)" of every failed negated test

  std::vector<Object> objects_;
  std::unordered_map<std::string, int> object_index_;
  std::vector<std::unique_ptr<Instance>> instances_;
  std::unordered_map<std::string, int> instance_index_;
  std::unordered_map<std::string, FactInfo> facts_;  // real facts
  std::unordered_map<std::string, FactInfo> opt_;    // optimistic facts of the last instantiation
  std::unordered_map<std::string, std::vector<const FactInfo*>> real_index_, opt_index_;  // by predicate
  std::vector<const FactInfo*> real_order_, opt_order_;  // in the order they were added
  std::vector<GFact> fluent_init_;
  pddl::Condition goal_, plan_goal_;
  int counter_ = 0;

  std::vector<Skeleton> skeletons_;
  std::priority_queue<Binding, std::vector<Binding>, BindingLess> queue_;
  long long binding_order_ = 0;
  Binding last_binding_;
  double stream_work_ = 0;  // work of every stream call so far
  int complexity_ = 0;
  bool include_deferred_ = false;  // deferred instances (Generator::deferred) count from now on
  bool deferred_skipped_ = false;  // the last instantiation left one out
  bool search_exhausted_ = false;
  bool new_facts_ = false;
  int level_ = 0;

  std::vector<GAction> plan_;
  Status status_ = Status::IN_PROGRESS;
  bool initialized_ = false;
  Statistics stats_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pushtamp::tamp
