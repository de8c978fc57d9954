// scene estimation from one 640 x 480 depth image (the target: <= 10 ms): the noisy
// 16UC1 image of an 8-cube interlock scene in, the binary images and every cube's pose out.
//   ./build/bench/bench_perception --benchmark_min_time=2
// results and the command that made them: docs/BENCHMARKS.md
#include <memory>

#include <benchmark/benchmark.h>

#include "engine/perception/cube_estimator.h"
#include "engine/perception/images.h"
#include "engine/perception/observer.h"
#include "engine/render/egl_context.h"
#include "engine/scene/scene_generators.h"

namespace {

using namespace pushtamp;

struct Input {
  scene::Scene scene;
  cv::Mat depth_mm;
  perception::ObservationConfig config;
};

// rendered once: the depth with the sensor noise model, as the camera would send it
const Input& TheInput() {
  static const Input input = [] {
    const auto context = render::EglContext::Create();
    Input in;
    in.config = perception::DefaultObservationConfig();
    perception::Observer observer(in.config);
    in.scene = scene::GenerateInterlock(8, 3, scene::DefaultGeneratorConfig());
    const cv::Mat clean = perception::DepthImage(observer.CameraFrame(in.scene));
    in.depth_mm = perception::DepthToMillimetres(perception::AddDepthNoise(clean, perception::DefaultDepthNoiseConfig(), 3));
    return in;
  }();
  return input;
}

// the whole estimate: conversion, hole filling, binary images, cube poses, the scene
void BM_EstimateScene(benchmark::State& state) {
  const Input& in = TheInput();
  const perception::DepthObservationOptions options = perception::DepthObservationOptionsOf(in.config);
  const perception::CubeEstimatorConfig estimator = perception::DefaultCubeEstimatorConfig();
  for (auto _ : state) {
    perception::SceneEstimate e = perception::EstimateScene(in.depth_mm, in.config.camera, in.scene, in.scene.blocks.front(),
                                                            options, estimator);
    if (e.cubes.cubes.size() != in.scene.blocks.size()) state.SkipWithError("wrong number of cubes");
    benchmark::DoNotOptimize(e.scene.blocks.data());
  }
}
BENCHMARK(BM_EstimateScene)->Unit(benchmark::kMillisecond);

// the cube poses alone, from depth already cleaned
void BM_EstimateCubes(benchmark::State& state) {
  const Input& in = TheInput();
  const cv::Mat clean = perception::CleanDepth(perception::DepthToMetres(in.depth_mm));
  const perception::CubeEstimatorConfig estimator = perception::DefaultCubeEstimatorConfig();
  for (auto _ : state) {
    perception::CubeEstimate e = perception::EstimateCubes(clean, in.config.camera, in.scene.bin, estimator);
    benchmark::DoNotOptimize(e.cubes.data());
  }
}
BENCHMARK(BM_EstimateCubes)->Unit(benchmark::kMillisecond);

// hole filling and the median alone
void BM_CleanDepth(benchmark::State& state) {
  const cv::Mat depth_m = perception::DepthToMetres(TheInput().depth_mm);
  for (auto _ : state) {
    cv::Mat c = perception::CleanDepth(depth_m);
    benchmark::DoNotOptimize(c.data);
  }
}
BENCHMARK(BM_CleanDepth)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
