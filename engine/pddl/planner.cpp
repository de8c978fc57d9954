#include "engine/pddl/planner.h"

#include <chrono>

#include "engine/pddl/parser.h"

namespace pushtamp::pddl {

PlanResult Solve(const Domain& domain, const Problem& problem, const SearchOptions& options, Task* task_out) {
  auto t0 = std::chrono::steady_clock::now();
  // reading the cpu clock is a system call: only when the limit is on it
  const bool cpu = options.time_limit_clock == TimeLimitClock::kThreadCpu;
  const double cpu0 = cpu ? ThreadCpuSeconds() : 0;
  Task task = BuildTask(domain, problem);
  PlanResult r;
  r.grounding = task.stats;
  r.num_facts = static_cast<int>(task.facts.size());
  r.num_operators = static_cast<int>(task.operators.size());
  r.num_axioms = static_cast<int>(task.axioms.size());
  SearchOptions o = options;
  if (o.time_limit_s > 0) {
    o.time_limit_s -= cpu ? ThreadCpuSeconds() - cpu0
                          : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o.time_limit_s <= 0) o.time_limit_s = 1e-9;
  }
  auto engine = MakeSearch(task, o);
  r.status = engine->search();
  r.search = engine->statistics();
  if (r.solved()) {
    r.operators = engine->plan();
    r.cost = engine->plan_cost();
    for (int op : r.operators) r.steps.push_back(task.operators[op].name);
  }
  r.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (cpu) r.total_cpu_seconds = ThreadCpuSeconds() - cpu0;
  engine.reset();
  if (task_out) *task_out = std::move(task);
  return r;
}

PlanResult SolveFiles(const std::filesystem::path& domain, const std::filesystem::path& problem,
                      const SearchOptions& options, Task* task_out) {
  auto t0 = std::chrono::steady_clock::now();
  const bool cpu = options.time_limit_clock == TimeLimitClock::kThreadCpu;
  const double cpu0 = cpu ? ThreadCpuSeconds() : 0;
  Domain d = ParseDomainFile(domain);
  Problem p = ParseProblemFile(problem, d);
  PlanResult r = Solve(d, p, options, task_out);
  r.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (cpu) r.total_cpu_seconds = ThreadCpuSeconds() - cpu0;
  return r;
}

}  // namespace pushtamp::pddl
