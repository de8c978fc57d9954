// tamp solver benchmarks (results with their commands in docs/benchmarks/tamp.md)
//
//   bench_tamp --benchmark_filter=spread5          one solvable, spread-out 5-block scene, repeated
//   bench_tamp --benchmark_filter=sweep            random uniform scenes for 4..8 blocks
//   bench_tamp --benchmark_filter=interlock        time to the unsolvable verdict on 5-block interlocks
//   bench_tamp --benchmark_filter=agree            adaptive vs incremental verdicts on random scenes
//   bench_tamp --benchmark_filter=execute          the spread-out 5-block plan run in physics and kinematically
//                                                  (cpu seconds per cube: counter cpu_s_per_cube)
// environment: PUSHTAMP_TAMP_COUNT (scenes per block count, default 100), PUSHTAMP_TAMP_TIME_LIMIT
// (seconds, default 20), PUSHTAMP_TAMP_BLOCKS (agree: blocks per scene, default 5).
// one line per scene goes to stderr.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/scene/scene_generators.h"
#include "engine/tamp/execution.h"
#include "engine/tamp/solver.h"

namespace {

using namespace pushtamp;

double EnvNumber(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::atof(v) : fallback;
}

const tamp::Solver& TheSolver() {
  static const tamp::Solver s;
  return s;
}

scene::Box Cube(int i, double x, double y) {
  scene::Box b;
  b.name = "block_" + std::to_string(i);
  b.size_m = Eigen::Vector3d::Constant(0.05);
  b.mass_kg = 1.0;
  b.p_WB = Eigen::Vector3d(x, y, 0.025);
  return b;
}

// cpu seconds of the calling thread (per-scene times that the machine's load does not inflate)
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

void BM_Spread5(benchmark::State& state) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  s.blocks = {Cube(0, 0.44, -0.10), Cube(1, 0.56, -0.10), Cube(2, 0.44, 0.10), Cube(3, 0.56, 0.10), Cube(4, 0.50, 0.0)};
  TheSolver();
  int solved = 0, runs = 0;
  for (auto _ : state) {
    const tamp::SolveResult r = TheSolver().solve(s, 20.0);
    solved += r.solved();
    ++runs;
  }
  state.counters["solved_fraction"] = static_cast<double>(solved) / std::max(1, runs);
}
BENCHMARK(BM_Spread5)->Name("spread5")->Unit(benchmark::kMillisecond)->MinTime(3.0);

// one plan of five picks and places, solved once, then executed: arg 0 physical, 1 kinematic
void BM_Execute(benchmark::State& state) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  s.blocks = {Cube(0, 0.44, -0.10), Cube(1, 0.56, -0.10), Cube(2, 0.44, 0.10), Cube(3, 0.56, 0.10), Cube(4, 0.50, 0.0)};
  const tamp::SolveResult plan = TheSolver().solve(s, 20.0);
  if (!plan.solved()) {
    state.SkipWithError("the spread-out scene was not solved");
    return;
  }
  execute::ExecuteConfig config = execute::DefaultExecuteConfig();
  config.mode = state.range(0) == 0 ? execute::ExecutionMode::kPhysical : execute::ExecutionMode::kKinematic;
  int ok = 0, runs = 0;
  double cpu_s = 0.0, simulated_s = 0.0, tracking_rad = 0.0, torque = 0.0;
  for (auto _ : state) {
    const double t0 = ThreadCpuSeconds();
    const tamp::ExecutionResult e = tamp::ExecutePlan(TheSolver().model(), s, plan, motion::DefaultMotionConfig(), config);
    cpu_s += ThreadCpuSeconds() - t0;
    simulated_s += e.simulated_s;
    tracking_rad = std::max(tracking_rad, e.max_tracking_error_rad);
    torque = std::max(torque, e.max_torque_fraction);
    ok += e.succeeded();
    ++runs;
  }
  state.SetLabel(execute::ToString(config.mode));
  state.counters["succeeded_fraction"] = static_cast<double>(ok) / std::max(1, runs);
  state.counters["cpu_s_per_cube"] = cpu_s / std::max(1, runs) / 5.0;
  state.counters["simulated_s"] = simulated_s / std::max(1, runs);
  state.counters["max_tracking_error_rad"] = tracking_rad;
  state.counters["max_torque_fraction"] = torque;
}
BENCHMARK(BM_Execute)->Name("execute")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_Sweep(benchmark::State& state) {
  const int blocks = static_cast<int>(state.range(0));
  const int count = static_cast<int>(EnvNumber("PUSHTAMP_TAMP_COUNT", 100));
  const double limit = EnvNumber("PUSHTAMP_TAMP_TIME_LIMIT", 20.0);
  const auto cfg = scene::DefaultGeneratorConfig();
  TheSolver();
  for (auto _ : state) {
    std::vector<double> solved_s, failed_s, solved_cpu_s, failed_cpu_s;
    int timeouts = 0;
    for (int seed = 0; seed < count; ++seed) {
      const scene::Scene s = scene::GenerateUniform(blocks, static_cast<std::uint64_t>(seed), cfg);
      const double c0 = ThreadCpuSeconds();
      const tamp::SolveResult r = TheSolver().solve(s, limit);
      const double cpu_s = ThreadCpuSeconds() - c0;
      (r.solved() ? solved_s : failed_s).push_back(r.stats.total_s);
      (r.solved() ? solved_cpu_s : failed_cpu_s).push_back(cpu_s);
      timeouts += r.status == tamp::Status::TIMEOUT;
      std::fprintf(stderr, "blocks %d seed %d %s %.4f s wall %.4f s cpu\n", blocks, seed, tamp::ToString(r.status),
                   r.stats.total_s, cpu_s);
    }
    state.counters["scenes"] = count;
    state.counters["solved"] = static_cast<double>(solved_s.size());
    state.counters["timeouts"] = timeouts;
    state.counters["solved_median_ms"] = 1e3 * Quantile(solved_s, 0.5);
    state.counters["solved_p95_ms"] = 1e3 * Quantile(solved_s, 0.95);
    state.counters["unsolvable_median_ms"] = 1e3 * Quantile(failed_s, 0.5);
    state.counters["unsolvable_p95_ms"] = 1e3 * Quantile(failed_s, 0.95);
    state.counters["solved_cpu_median_ms"] = 1e3 * Quantile(solved_cpu_s, 0.5);
    state.counters["solved_cpu_p95_ms"] = 1e3 * Quantile(solved_cpu_s, 0.95);
    state.counters["unsolvable_cpu_median_ms"] = 1e3 * Quantile(failed_cpu_s, 0.5);
  }
}
BENCHMARK(BM_Sweep)->Name("sweep")->DenseRange(4, 8)->Iterations(1)->Unit(benchmark::kSecond);

void BM_Interlock(benchmark::State& state) {
  const int count = static_cast<int>(EnvNumber("PUSHTAMP_TAMP_COUNT", 100));
  const double limit = EnvNumber("PUSHTAMP_TAMP_TIME_LIMIT", 20.0);
  const auto cfg = scene::DefaultGeneratorConfig();
  TheSolver();
  for (auto _ : state) {
    std::vector<double> failed_s, failed_cpu_s;
    int solved = 0, timeouts = 0;
    for (int seed = 0; seed < count; ++seed) {
      const scene::Scene s = scene::GenerateInterlock(5, static_cast<std::uint64_t>(seed), cfg);
      const double c0 = ThreadCpuSeconds();
      const tamp::SolveResult r = TheSolver().solve(s, limit);
      const double cpu_s = ThreadCpuSeconds() - c0;
      solved += r.solved();
      timeouts += r.status == tamp::Status::TIMEOUT;
      if (r.status == tamp::Status::FAILED) {
        failed_s.push_back(r.stats.total_s);
        failed_cpu_s.push_back(cpu_s);
      }
      std::fprintf(stderr, "interlock seed %d %s %.4f s wall %.4f s cpu\n", seed, tamp::ToString(r.status),
                   r.stats.total_s, cpu_s);
    }
    state.counters["scenes"] = count;
    state.counters["solved"] = solved;
    state.counters["timeouts"] = timeouts;
    state.counters["failed_median_ms"] = 1e3 * Quantile(failed_s, 0.5);
    state.counters["failed_p95_ms"] = 1e3 * Quantile(failed_s, 0.95);
    state.counters["failed_cpu_median_ms"] = 1e3 * Quantile(failed_cpu_s, 0.5);
    state.counters["failed_cpu_p95_ms"] = 1e3 * Quantile(failed_cpu_s, 0.95);
  }
}
BENCHMARK(BM_Interlock)->Name("interlock")->Iterations(1)->Unit(benchmark::kSecond);

void BM_Agree(benchmark::State& state) {
  const int count = static_cast<int>(EnvNumber("PUSHTAMP_TAMP_COUNT", 50));
  const int blocks = static_cast<int>(EnvNumber("PUSHTAMP_TAMP_BLOCKS", 5));
  const double limit = EnvNumber("PUSHTAMP_TAMP_TIME_LIMIT", 60.0);
  const auto cfg = scene::DefaultGeneratorConfig();
  TheSolver();
  for (auto _ : state) {
    int agree = 0, disagree = 0, undecided = 0, solved = 0;
    for (int seed = 0; seed < count; ++seed) {
      const scene::Scene s = scene::GenerateUniform(blocks, static_cast<std::uint64_t>(seed), cfg);
      const tamp::SolveResult a = TheSolver().solve(s, limit, tamp::Algorithm::kAdaptive);
      const tamp::SolveResult i = TheSolver().solve(s, limit, tamp::Algorithm::kIncremental);
      const bool decided = a.status != tamp::Status::TIMEOUT && i.status != tamp::Status::TIMEOUT;
      if (!decided) {
        ++undecided;
      } else if (a.solved() == i.solved()) {
        ++agree;
      } else {
        ++disagree;
      }
      solved += a.solved();
      std::fprintf(stderr, "seed %d adaptive %s %.3f s incremental %s %.3f s\n", seed, tamp::ToString(a.status),
                   a.stats.total_s, tamp::ToString(i.status), i.stats.total_s);
    }
    state.counters["agree"] = agree;
    state.counters["disagree"] = disagree;
    state.counters["undecided"] = undecided;
    state.counters["adaptive_solved"] = solved;
  }
}
BENCHMARK(BM_Agree)->Name("agree")->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
