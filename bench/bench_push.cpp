// one push end to end: plan + bullet physics + observation + validity, per push
#include <algorithm>
#include <chrono>
#include <random>

#include <time.h>

#include <benchmark/benchmark.h>

#include "engine/motion/motion_config.h"
#include "engine/push/push_executor.h"
#include "engine/render/egl_context.h"
#include "engine/scene/scene_generators.h"

namespace {

using namespace pushtamp;

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * (v.size() - 1))];
}

// cpu time of the whole process (llvmpipe's threads included), milliseconds
double ProcessCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// everything a push needs, with random actions uniform over the push grid
struct PushRig {
  explicit PushRig(std::uint64_t seed) : rng(seed) {}

  push::PushAction RandomAction() {
    const push::PushGrid& g = executor.config().grid;
    std::uniform_int_distribution<int> ux(0, g.cells_x - 1), uy(0, g.cells_y - 1);
    return {ux(rng), uy(rng), ux(rng), uy(rng)};
  }
  Eigen::VectorXd StartConfiguration(const scene::Scene& s) const {
    return model.FullPositions(Eigen::Map<const Eigen::VectorXd>(s.robot.q_rad.data(), 7), s.robot.finger_m);
  }

  std::unique_ptr<render::EglContext> context = render::EglContext::Create();
  robot::RobotModel model = robot::RobotModel::LoadDefault();
  perception::Observer observer{perception::DefaultObservationConfig()};
  push::PushExecutor executor{model, observer, push::DefaultPushConfig(), motion::DefaultMotionConfig()};
  scene::GeneratorConfig generator = scene::DefaultGeneratorConfig();
  std::mt19937_64 rng;
};

// per-push times of one benchmark run: wall and cpu, over all pushes and over the executed ones
struct PushTimes {
  std::vector<double> all_ms, cpu_ms, executed_ms, executed_cpu_ms;
  void Add(double ms, double cpu, bool executed) {
    all_ms.push_back(ms);
    cpu_ms.push_back(cpu);
    if (!executed) return;
    executed_ms.push_back(ms);
    executed_cpu_ms.push_back(cpu);
  }
};

// median and p95 of each as counters (the executed ones only where some executed)
void ReportTimes(benchmark::State& state, const PushTimes& t) {
  state.counters["pushes"] = static_cast<double>(t.all_ms.size());
  state.counters["executed"] = static_cast<double>(t.executed_ms.size());
  state.counters["median_ms"] = Percentile(t.all_ms, 0.5);
  state.counters["p95_ms"] = Percentile(t.all_ms, 0.95);
  state.counters["cpu_median_ms"] = Percentile(t.cpu_ms, 0.5);
  state.counters["cpu_p95_ms"] = Percentile(t.cpu_ms, 0.95);
  if (t.executed_ms.empty()) return;
  state.counters["executed_median_ms"] = Percentile(t.executed_ms, 0.5);
  state.counters["executed_p95_ms"] = Percentile(t.executed_ms, 0.95);
  state.counters["executed_cpu_median_ms"] = Percentile(t.executed_cpu_ms, 0.5);
  state.counters["executed_cpu_p95_ms"] = Percentile(t.executed_cpu_ms, 0.95);
}

// random pushes on random 8-block interlock scenes; each push timed on its own
void BM_PushEndToEnd(benchmark::State& state) {
  PushRig rig(5);
  PushTimes times;
  std::vector<double> plan_ms, sim_ms, observe_ms;
  int valid = 0;
  for (auto _ : state) {
    for (int i = 0; i < static_cast<int>(state.range(0)); ++i) {
      const scene::Scene s = scene::GenerateInterlock(8, static_cast<std::uint64_t>(i), rig.generator);
      const push::PushAction a = rig.RandomAction();
      const Eigen::VectorXd q = rig.StartConfiguration(s);
      const auto t0 = std::chrono::steady_clock::now();
      const double cpu0 = ProcessCpuMs();
      const push::PushResult r = rig.executor.Execute(s, a, q);
      const double cpu = ProcessCpuMs() - cpu0;
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      times.Add(ms, cpu, r.valid_i);
      if (r.valid_i) {
        plan_ms.push_back(r.plan_s * 1e3);
        sim_ms.push_back(r.simulate_s * 1e3);
        observe_ms.push_back(r.observe_s * 1e3);
      }
      valid += r.valid() ? 1 : 0;
    }
  }
  ReportTimes(state, times);
  state.counters["valid"] = valid;
  if (!times.executed_ms.empty()) {
    state.counters["plan_median_ms"] = Percentile(plan_ms, 0.5);
    state.counters["physics_median_ms"] = Percentile(sim_ms, 0.5);
    state.counters["observe_median_ms"] = Percentile(observe_ms, 0.5);
  }
}
BENCHMARK(BM_PushEndToEnd)->Arg(100)->Iterations(1)->Unit(benchmark::kMillisecond);

// pushes as an episode makes them: 10 scenes x 10 pushes, each push starting from the last
// one's scene, robot configuration and observation (so one render per push)
void BM_PushInAnEpisode(benchmark::State& state) {
  PushRig rig(7);
  PushTimes times;
  int valid = 0;
  for (auto _ : state) {
    for (int episode = 0; episode < 10; ++episode) {
      scene::Scene s = scene::GenerateInterlock(5, static_cast<std::uint64_t>(100 + episode), rig.generator);
      Eigen::VectorXd q = rig.StartConfiguration(s);
      perception::Observation obs = rig.observer.Observe(s);
      for (int k = 0; k < 10; ++k) {
        const push::PushAction a = rig.RandomAction();
        const auto t0 = std::chrono::steady_clock::now();
        const double cpu0 = ProcessCpuMs();
        push::PushResult r = rig.executor.Execute(s, a, q, &obs);
        const double cpu = ProcessCpuMs() - cpu0;
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        times.Add(ms, cpu, r.valid_i);
        valid += r.valid() ? 1 : 0;
        s = r.scene_after;
        q = r.q_after;
        obs = std::move(r.observation_after);
      }
    }
  }
  ReportTimes(state, times);
  state.counters["valid"] = valid;
}
BENCHMARK(BM_PushInAnEpisode)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
