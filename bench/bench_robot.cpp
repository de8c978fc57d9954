// ik solve time over random top-down tool poses above the bin
#include <algorithm>
#include <chrono>
#include <random>

#include <benchmark/benchmark.h>

#include "engine/common/rotation.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/robot_model.h"

namespace {

using namespace pushtamp;

// the ik test's distribution: random top-down tool poses over the bin interior
struct IkRig {
  explicit IkRig(std::uint64_t seed) : rng(seed) {}
  Eigen::Isometry3d RandomTarget() { return TopDownPose({ux(rng), uy(rng), uz(rng)}, uyaw(rng)); }

  robot::RobotModel m = robot::RobotModel::LoadDefault();
  robot::InverseKinematics ik{m.tree, m.base_link, m.tool_link};
  Eigen::VectorXd seed = m.FullPositions((Eigen::VectorXd(7) << 0, 0, 0, -0.5, 0, 0.5, 0).finished(), 0.0);
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> ux{0.39, 0.61}, uy{-0.17, 0.17}, uz{0.02, 0.20}, uyaw{-M_PI / 2, M_PI / 2};
};

// throughput: mean time per solve over the same 1000 targets
void BM_IkTopDownOverBin(benchmark::State& state) {
  IkRig rig(1);
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < 1000; ++i) targets.push_back(rig.RandomTarget());
  size_t i = 0;
  int failures = 0;
  for (auto _ : state) {
    robot::IkOptions options;
    options.seed = i;
    const robot::IkResult r = rig.ik.Solve(targets[i++ % targets.size()], rig.seed, options);
    failures += r.success ? 0 : 1;
    benchmark::DoNotOptimize(r.q.data());
  }
  state.counters["failures"] = failures;
}
BENCHMARK(BM_IkTopDownOverBin)->Unit(benchmark::kMicrosecond)->Iterations(1000);

// per-solve distribution: time each solve on its own and report median and p95
void BM_IkPerSolveDistribution(benchmark::State& state) {
  IkRig rig(2);
  std::vector<double> times_us;
  for (auto _ : state) {
    times_us.clear();
    for (int i = 0; i < 1000; ++i) {
      const Eigen::Isometry3d target = rig.RandomTarget();
      robot::IkOptions options;
      options.seed = static_cast<std::uint64_t>(i);
      const auto t0 = std::chrono::steady_clock::now();
      const robot::IkResult r = rig.ik.Solve(target, rig.seed, options);
      const auto t1 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(r.q.data());
      times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  }
  std::sort(times_us.begin(), times_us.end());
  state.counters["median_us"] = times_us[times_us.size() / 2];
  state.counters["p95_us"] = times_us[static_cast<size_t>(0.95 * (times_us.size() - 1))];
  state.counters["max_us"] = times_us.back();
}
BENCHMARK(BM_IkPerSolveDistribution)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
