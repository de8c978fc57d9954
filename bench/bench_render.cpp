// one observation (render + readback + opencv) on whatever egl gives: llvmpipe here.
//   ./build/bench/bench_render --benchmark_min_time=2
// results and the command that made them: docs/benchmarks/render.md
#include <memory>

#include <benchmark/benchmark.h>

#include "engine/perception/images.h"
#include "engine/perception/observer.h"
#include "engine/render/egl_context.h"
#include "engine/scene/scene_generators.h"

namespace {

using namespace pushtamp;

render::EglContext& Context() {
  static std::unique_ptr<render::EglContext> context = render::EglContext::Create();
  return *context;
}

// the depth camera resized to width x height; sampling 0: grid cameras (the default, where
// the depth camera's size does not matter), 1: the depth camera's image is searched
perception::ObservationConfig Config(int width, int height, int sampling) {
  perception::ObservationConfig config = perception::DefaultObservationConfig();
  config.camera = config.camera.Resized(width, height);
  config.sampling = sampling == 0 ? perception::Sampling::kGridCameras : perception::Sampling::kDepthCamera;
  return config;
}

// full observation: draw, read back depth + ids, both binary images
void BM_Observation(benchmark::State& state) {
  Context();
  perception::Observer observer(
      Config(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), static_cast<int>(state.range(2))));
  const scene::Scene scene = scene::GenerateUniform(6, 1, scene::DefaultGeneratorConfig());
  for (auto _ : state) {
    perception::Observation obs = observer.Observe(scene);
    benchmark::DoNotOptimize(obs.objects.data);
  }
  state.SetLabel(Context().renderer());
}
BENCHMARK(BM_Observation)
    ->ArgNames({"w", "h", "depth_camera"})
    ->Args({640, 480, 0})
    ->Args({100, 100, 1})
    ->Args({640, 480, 1})
    ->Unit(benchmark::kMillisecond);

// the opencv part alone of the depth camera sampling: depth -> object and bin top views
void BM_TopViews(benchmark::State& state) {
  Context();
  perception::Observer observer(Config(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 1));
  const scene::Scene scene = scene::GenerateUniform(6, 1, scene::DefaultGeneratorConfig());
  const perception::Observation obs = observer.Observe(scene);
  const cv::Mat depth = perception::DepthImage(obs.frame);
  const auto& c = observer.config();
  for (auto _ : state) {
    cv::Mat objects = perception::BinaryTopView(depth, c.camera, obs.object_grid, c.top_view);
    cv::Mat bin = perception::BinaryTopView(depth, c.camera, obs.bin_grid, c.top_view);
    benchmark::DoNotOptimize(objects.data);
    benchmark::DoNotOptimize(bin.data);
  }
}
BENCHMARK(BM_TopViews)->Args({100, 100})->Args({640, 480})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
