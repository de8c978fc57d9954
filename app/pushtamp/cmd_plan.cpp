// pushtamp plan: parse, ground and solve a pddl task; print the ipc plan and search statistics
#include <cstdio>
#include <iostream>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/pddl/parser.h"
#include "engine/pddl/plan.h"
#include "engine/pddl/planner.h"

namespace pushtamp::app {

namespace {

struct PlanArgs {
  std::string domain;
  std::string problem;
  std::string search = "lazy-ff";
  double time_limit_s = 30;
  bool cpu_time = false;
  std::string plan_out;
  std::string validate;
  bool json = false;
};

void Run(const PlanArgs& a) {
  pddl::SearchOptions options = pddl::SearchOptionsByName(a.search);
  options.time_limit_s = a.time_limit_s;
  if (a.cpu_time) options.time_limit_clock = pddl::TimeLimitClock::kThreadCpu;
  // a search still running after 1 s tries once to prove the task unsolvable by projection
  options.unsolvability_check_after_s = 1.0;
  pddl::Task task;
  pddl::Domain domain = pddl::ParseDomainFile(a.domain);
  pddl::Problem problem = pddl::ParseProblemFile(a.problem, domain);

  // --validate checks a plan file instead of searching
  if (!a.validate.empty()) {
    task = pddl::BuildTask(domain, problem);
    pddl::ValidationResult v = pddl::ValidatePlan(task, pddl::ParsePlanText(ReadTextFile(a.validate)));
    nlohmann::json result = {{"plan", a.validate}, {"valid", v.valid}, {"message", v.message}, {"cost", v.cost}};
    if (!v.valid) result["failed_step"] = v.failed_step + 1;
    PrintResult(a.json, result, [&] { std::printf("%s\n", v.message.c_str()); });
    if (!v.valid) throw ExitStatus{1};
    return;
  }

  pddl::PlanResult r = pddl::Solve(domain, problem, options, &task);
  std::string text = r.solved() ? pddl::FormatPlan(task, r.operators) : "";
  bool valid = false;
  if (r.solved()) {
    pddl::ValidationResult v = pddl::ValidatePlan(task, r.operators);
    valid = v.valid;
    if (!v.valid) throw Error("internal: the plan found does not validate: " + v.message);
    if (!a.plan_out.empty()) WriteTextFileAtomic(a.plan_out, text);
  }
  nlohmann::json result = {
      {"domain", a.domain},
      {"problem", a.problem},
      {"search", a.search},
      {"status", pddl::ToString(r.status)},
      {"plan", r.steps},
      {"plan_length", r.steps.size()},
      {"plan_cost", r.cost},
      {"valid", valid},
      {"task", {{"facts", r.num_facts}, {"operators", r.num_operators}, {"axioms", r.num_axioms}}},
      {"grounding_s", r.grounding.seconds},
      {"search_stats",
       {{"expanded", r.search.expanded},
        {"generated", r.search.generated},
        {"evaluated", r.search.evaluated},
        {"dead_ends", r.search.dead_ends},
        {"restarts", r.search.restarts},
        {"initial_h", r.search.initial_h},
        {"proved_unsolvable_by_projection", r.search.proved_unsolvable_by_projection},
        {"seconds", r.search.seconds}}},
      {"total_s", r.total_seconds},
  };
  if (a.cpu_time) result["total_cpu_s"] = r.total_cpu_seconds;
  if (!a.plan_out.empty() && r.solved()) result["plan_written_to"] = a.plan_out;
  PrintResult(a.json, result, [&] {
    std::printf("%s", text.c_str());
    std::printf("; %s: %s, %zu steps, cost %d\n", a.search.c_str(), pddl::ToString(r.status), r.steps.size(), r.cost);
    std::printf("; task: %d facts, %d operators, %d axioms, grounded in %.3f s\n", r.num_facts, r.num_operators,
                r.num_axioms, r.grounding.seconds);
    std::printf("; search: %zu expanded, %zu generated, %zu evaluated, initial h %d, %.3f s; total %.3f s\n",
                r.search.expanded, r.search.generated, r.search.evaluated, r.search.initial_h, r.search.seconds,
                r.total_seconds);
    if (!a.plan_out.empty() && r.solved()) std::printf("; plan written to %s\n", a.plan_out.c_str());
  });
  // 1: no plan (proved unsolvable), 2: time limit reached
  if (r.status == pddl::SearchStatus::FAILED) throw ExitStatus{1};
  if (r.status == pddl::SearchStatus::TIMEOUT) throw ExitStatus{2};
}

}  // namespace

void RegisterPlanCommand(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("plan", "solve a pddl task: parse, ground, heuristic search, ipc plan");
  cmd->add_option("domain", args->domain, "domain.pddl")->required()->check(CLI::ExistingFile);
  cmd->add_option("problem", args->problem, "problem.pddl")->required()->check(CLI::ExistingFile);
  cmd->add_option("--search", args->search,
                  "lazy-ff (default), lazy-add, eager-ff, eager-add, wastar, astar, bfs, lazy-lm, lazy-lm-ff, ehc, "
                  "lazy-ff-type, lazy-lm-type, lazy-lm-ff-type, lazy-ff-restart, portfolio")
      ->check(CLI::IsMember({"lazy-ff", "lazy-add", "eager-ff", "eager-add", "wastar", "astar", "bfs", "lazy-lm",
                             "lazy-lm-ff", "ehc", "lazy-ff-type", "lazy-lm-type", "lazy-lm-ff-type",
                             "lazy-ff-restart", "portfolio"}));
  cmd->add_option("--time-limit", args->time_limit_s, "search time limit in seconds (0: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--cpu-time", args->cpu_time, "count the time limit in cpu seconds of the planner (default: wall)");
  cmd->add_option("--plan-out", args->plan_out, "write the ipc plan to this file");
  cmd->add_option("--validate", args->validate, "validate this plan file instead of searching");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
