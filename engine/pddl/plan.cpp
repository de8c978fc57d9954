#include "engine/pddl/plan.h"

#include <cctype>
#include <sstream>

#include "engine/pddl/state_space.h"

namespace pushtamp::pddl {

std::string FormatPlan(const Task& task, const std::vector<int>& plan) {
  std::string out;
  int cost = 0;
  for (int o : plan) {
    out += task.operators[o].name + "\n";
    cost += task.operators[o].cost;
  }
  out += "; cost = " + std::to_string(cost) + (task.unit_cost ? " (unit cost)" : " (general cost)") + "\n";
  return out;
}

std::vector<std::string> ParsePlanText(const std::string& text) {
  std::vector<std::string> steps;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    size_t semi = line.find(';');
    if (semi != std::string::npos) line.resize(semi);
    size_t open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos || close < open) continue;
    std::string body = line.substr(open + 1, close - open - 1);
    std::istringstream words(body);
    std::string w, step = "(";
    while (words >> w) {
      for (char& c : w) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      step += (step.size() > 1 ? " " : "") + w;
    }
    steps.push_back(step + ")");
  }
  return steps;
}

namespace {

// the first precondition of `op` that fails in s, as text
std::string FirstFailure(const Task& task, const uint64_t* s, const Operator& op) {
  for (int f : op.pre_pos)
    if (!StateSpace::Holds(s, f)) return "precondition " + task.facts[f].name + " is false";
  for (int f : op.pre_neg)
    if (StateSpace::Holds(s, f)) return "precondition (not " + task.facts[f].name + ") is false";
  return "";
}

ValidationResult Replay(const Task& task, const std::vector<std::vector<int>>& candidates,
                        const std::vector<std::string>& names) {
  ValidationResult r;
  StateSpace space(task);
  PackedState s = space.InitialState(), next(space.words());
  for (size_t i = 0; i < candidates.size(); ++i) {
    std::string where = "step " + std::to_string(i + 1) + " " + names[i];
    if (candidates[i].empty()) {
      r.failed_step = static_cast<int>(i);
      r.message = where + ": no such operator in the grounded task (unknown action, wrong arguments, or unreachable)";
      return r;
    }
    int chosen = -1;
    for (int o : candidates[i])
      if (space.IsApplicable(s.data(), o)) {
        chosen = o;
        break;
      }
    if (chosen < 0) {
      r.failed_step = static_cast<int>(i);
      r.message = where + ": not applicable: " + FirstFailure(task, s.data(), task.operators[candidates[i][0]]);
      return r;
    }
    space.Apply(s.data(), chosen, next.data());
    std::swap(s, next);
    r.cost += task.operators[chosen].cost;
  }
  r.failed_step = static_cast<int>(candidates.size());
  if (task.goal_impossible) {
    r.message = "the goal can never hold (it needs a fact no operator reaches)";
    return r;
  }
  for (int f : task.goal_pos)
    if (!StateSpace::Holds(s.data(), f)) {
      r.message = "after the last step the goal " + task.facts[f].name + " is false";
      return r;
    }
  for (int f : task.goal_neg)
    if (StateSpace::Holds(s.data(), f)) {
      r.message = "after the last step the goal (not " + task.facts[f].name + ") is false";
      return r;
    }
  r.valid = true;
  r.failed_step = -1;
  r.message = "plan valid, " + std::to_string(candidates.size()) + " steps, cost " + std::to_string(r.cost);
  return r;
}

}  // namespace

ValidationResult ValidatePlan(const Task& task, const std::vector<int>& plan) {
  std::vector<std::vector<int>> cands;
  std::vector<std::string> names;
  for (int o : plan) {
    cands.push_back({o});
    names.push_back(task.operators[o].name);
  }
  return Replay(task, cands, names);
}

ValidationResult ValidatePlan(const Task& task, const std::vector<std::string>& steps) {
  std::vector<std::vector<int>> cands;
  for (const auto& s : steps) cands.push_back(task.FindOperators(s));
  return Replay(task, cands, steps);
}

}  // namespace pushtamp::pddl
