// demo recording: what recording adds to each teleoperation step, and how many bag bytes a step
// (and so a minute of teleoperation) costs
#include <filesystem>

#include <benchmark/benchmark.h>

#include "engine/perception/observer.h"
#include "engine/record/recorder.h"
#include "engine/render/egl_context.h"
#include "engine/scene/scene_generators.h"

namespace {

using namespace pushtamp;

const robot::RobotModel& Model() {
  static const robot::RobotModel m = robot::RobotModel::LoadDefault();
  return m;
}

// the default 5-cube interlock; the jogs go back and forth 1 cm over the bin (nothing touched)
const scene::Scene& Scene5() {
  static const scene::Scene s = scene::GenerateInterlock(5, 0, scene::DefaultGeneratorConfig());
  return s;
}

nlohmann::json Jog(int k) { return record::JogToolAction(Eigen::Vector3d(0, (k % 2 ? -0.01 : 0.01), 0), 0.0); }

// the jog alone: the teleop's ik and bullet steps
void BM_JogUnrecorded(benchmark::State& state) {
  teleop::Teleop t(Model(), Scene5());
  record::ActionContext context;
  int k = 0;
  for (auto _ : state) record::Apply(t, Jog(k++), "bench", context);
}
BENCHMARK(BM_JogUnrecorded)->Unit(benchmark::kMicrosecond);

// the same jog recorded: action, snapshot and joint state written (lz4 or no compression);
// observations: arg 1 renders and writes both binary images every step (as when cubes move)
void BM_JogRecorded(benchmark::State& state) {
  const bool lz4 = state.range(0) != 0, observe = state.range(1) != 0;
  std::unique_ptr<render::EglContext> gl;
  std::unique_ptr<perception::Observer> observer;
  record::ObserveFn fn;
  if (observe) {
    gl = render::EglContext::Create();
    observer = std::make_unique<perception::Observer>(perception::DefaultObservationConfig());
    fn = [&](const scene::Scene& s) { return observer->Observe(s); };
  }
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "pushtamp_bench_record.bag";
  teleop::Teleop t(Model(), Scene5());
  record::ActionContext context;
  record::RecorderOptions options;
  options.compression = lz4 ? record::BagCompression::kLz4 : record::BagCompression::kNone;
  options.observe_change_m = observe ? -1.0 : 0.001;  // -1: every step
  int steps = 0;
  {
    record::Recorder r(path, t, context, fn, options);
    for (auto _ : state) {
      r.Apply(Jog(steps++));
    }
    r.Close();
  }
  const double bytes = static_cast<double>(std::filesystem::file_size(path));
  state.counters["bag_bytes_per_step"] = bytes / std::max(steps, 1);
  // a key held in the studio repeats every 0.05 s (imgui's default): 1200 jogs a minute
  state.counters["bag_MB_per_minute_at_20_jogs_per_s"] = bytes / std::max(steps, 1) * 1200.0 / 1e6;
  state.SetLabel(std::string(lz4 ? "lz4" : "uncompressed") + (observe ? ", observation every step" : ", no observations"));
  std::filesystem::remove(path);
}
BENCHMARK(BM_JogRecorded)->Args({1, 0})->Args({0, 0})->Args({1, 1})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
