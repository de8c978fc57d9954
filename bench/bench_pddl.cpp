// pddl planner benchmarks: the sweep over ../shared/pddl-benchmarks (coverage, time, plan length per
// domain) and the per-call cost a tamp solver pays for small generated problems.
//
//   bench_pddl --benchmark_filter='sweep_first12'      first 12 instances of every domain
//   bench_pddl --benchmark_filter='sweep_all'          every instance
// environment: PUSHTAMP_PDDL_SEARCH (default lazy-ff), PUSHTAMP_PDDL_TIME_LIMIT (seconds, default 30),
// PUSHTAMP_PDDL_CLOCK (cpu, the default here: the limit counts this thread's cpu time, fair on a loaded
// machine; or wall), PUSHTAMP_PDDL_ONLY (comma-separated instance names, or
// name prefixes up to a '-', such as p06,f16-4,p38: only those).
// one line per instance goes to stderr, with wall and cpu seconds.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "engine/common/assets.h"
#include "engine/pddl/parser.h"
#include "engine/pddl/plan.h"
#include "engine/pddl/planner.h"

namespace {

namespace fs = std::filesystem;
using namespace pushtamp::pddl;

// PUSHTAMP_IPC_DIR, else ../shared/pddl-benchmarks beside the checkout
fs::path BenchDir() {
  if (const char* env = std::getenv("PUSHTAMP_IPC_DIR"); env && *env) return env;
  return fs::path(PUSHTAMP_SHARED_DIR) / "pddl-benchmarks";
}

// "p2" before "p10"
bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      long x = std::stol(a.substr(i, i2 - i)), y = std::stol(b.substr(j, j2 - j));
      if (x != y) return x < y;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// instance names from PUSHTAMP_PDDL_ONLY; empty: all
std::vector<std::string> OnlyInstances() {
  std::vector<std::string> out;
  const char* only = std::getenv("PUSHTAMP_PDDL_ONLY");
  if (!only) return out;
  std::stringstream ss(only);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<fs::path> Problems(const std::string& domain) {
  std::vector<fs::path> out;
  const std::vector<std::string> only = OnlyInstances();
  for (const auto& f : fs::directory_iterator(BenchDir() / domain)) {
    std::string name = f.path().filename().string();
    if (f.path().extension() != ".pddl" || name.find("domain") != std::string::npos) continue;
    const std::string stem = f.path().stem().string();
    auto picked = [&](const std::string& item) { return stem == item || stem.rfind(item + "-", 0) == 0; };
    if (!only.empty() && std::none_of(only.begin(), only.end(), picked)) continue;
    out.push_back(f.path());
  }
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) {
    return NaturalLess(a.filename().string(), b.filename().string());
  });
  return out;
}

SearchOptions Options() {
  const char* s = std::getenv("PUSHTAMP_PDDL_SEARCH");
  SearchOptions o = SearchOptionsByName(s ? s : "lazy-ff");
  const char* t = std::getenv("PUSHTAMP_PDDL_TIME_LIMIT");
  o.time_limit_s = t ? std::atof(t) : 30.0;
  const char* c = std::getenv("PUSHTAMP_PDDL_CLOCK");
  o.time_limit_clock = c && std::string(c) == "wall" ? TimeLimitClock::kWall : TimeLimitClock::kThreadCpu;
  // a search still running after 1 s tries a projection proof of unsolvability (2 s budget)
  const char* u = std::getenv("PUSHTAMP_PDDL_UNSOLVABILITY_CHECK_AFTER");
  o.unsolvability_check_after_s = u ? std::atof(u) : 1.0;
  // seed of type-based exploration (lazy-ff-type, lazy-lm-type)
  const char* seed = std::getenv("PUSHTAMP_PDDL_TYPE_SEED");
  if (seed) o.type_seed = std::strtoull(seed, nullptr, 10);
  return o;
}

void Sweep(benchmark::State& state, const std::string& domain, size_t limit) {
  auto problems = Problems(domain);
  if (limit && problems.size() > limit) problems.resize(limit);
  SearchOptions options = Options();
  for (auto _ : state) {
    int solved = 0, unsolvable = 0, timeouts = 0, invalid = 0;
    double total_s = 0, solved_s = 0, max_s = 0, total_cpu_s = 0, solved_cpu_s = 0, max_cpu_s = 0;
    long length = 0;
    for (const auto& p : problems) {
      Task task;
      PlanResult r = SolveFiles(BenchDir() / domain / "domain.pddl", p, options, &task);
      bool valid = r.solved() && ValidatePlan(task, r.operators).valid;
      if (r.solved()) {
        ++solved;
        solved_s += r.total_seconds;
        solved_cpu_s += r.total_cpu_seconds;
        length += static_cast<long>(r.steps.size());
        invalid += valid ? 0 : 1;
      }
      unsolvable += r.status == SearchStatus::FAILED ? 1 : 0;
      timeouts += r.status == SearchStatus::TIMEOUT ? 1 : 0;
      total_s += r.total_seconds;
      max_s = std::max(max_s, r.total_seconds);
      total_cpu_s += r.total_cpu_seconds;
      max_cpu_s = std::max(max_cpu_s, r.total_cpu_seconds);
      std::fprintf(stderr,
                   "%-16s %-24s %-8s len %4zu  wall %8.3f s  cpu %8.3f s  expanded %9zu generated %9zu evaluated %9zu  "
                   "facts %5d ops %6d axioms %5d%s%s\n",
                   domain.c_str(), p.filename().string().c_str(), ToString(r.status), r.steps.size(),
                   r.total_seconds, r.total_cpu_seconds, r.search.expanded, r.search.generated, r.search.evaluated, r.num_facts, r.num_operators, r.num_axioms,
                   r.search.proved_unsolvable_by_projection ? "  (projection proof)" : "",
                   r.solved() && !valid ? "  INVALID PLAN" : "");
    }
    state.counters["instances"] = static_cast<double>(problems.size());
    state.counters["solved"] = solved;
    state.counters["unsolvable"] = unsolvable;
    state.counters["timeouts"] = timeouts;
    state.counters["invalid"] = invalid;
    state.counters["total_s"] = total_s;
    state.counters["solved_s"] = solved_s;
    state.counters["max_s"] = max_s;
    state.counters["total_cpu_s"] = total_cpu_s;
    state.counters["solved_cpu_s"] = solved_cpu_s;
    state.counters["max_cpu_s"] = max_cpu_s;
    state.counters["plan_len"] = static_cast<double>(length);
  }
}

const char* kDomains[] = {"blocks", "depot", "gripper", "logistics00", "miconic-fulladl", "psr-middle"};

// the tamp use: the domain is parsed once, each call grounds and solves a small generated problem
void BM_TampSmallProblem(benchmark::State& state) {
  Domain d = ParseDomainFile(pushtamp::AssetPath("pddl/test/tamp-domain.pddl"));
  Problem p = ParseProblemFile(pushtamp::AssetPath("pddl/test/tamp-two.pddl"), d);
  size_t steps = 0;
  for (auto _ : state) {
    PlanResult r = Solve(d, p);
    steps = r.steps.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["plan_len"] = static_cast<double>(steps);
}
BENCHMARK(BM_TampSmallProblem)->Unit(benchmark::kMicrosecond);

// grounding alone on a mid-size task with axioms and conditional effects
void BM_GroundMiconic(benchmark::State& state) {
  Domain d = ParseDomainFile(BenchDir() / "miconic-fulladl" / "domain.pddl");
  Problem p = ParseProblemFile(BenchDir() / "miconic-fulladl" / "f20-0.pddl", d);
  for (auto _ : state) benchmark::DoNotOptimize(BuildTask(d, p));
}
BENCHMARK(BM_GroundMiconic)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  for (const char* domain : kDomains) {
    std::string name = domain;
    benchmark::RegisterBenchmark(("sweep_first12/" + name).c_str(),
                                 [name](benchmark::State& s) { Sweep(s, name, 12); })
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
    benchmark::RegisterBenchmark(("sweep_all/" + name).c_str(), [name](benchmark::State& s) { Sweep(s, name, 0); })
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
