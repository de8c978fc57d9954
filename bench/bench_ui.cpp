// frame time of the studio's whole ui, headless at 1280 x 720 (docs/benchmarks/ui.md):
// imgui frame + the 3d view rendered into its texture + the ui drawn, finished with glFinish
#include <memory>

#include <benchmark/benchmark.h>

#include "engine/render/gl.h"
#include "ui/headless.h"
#include "ui/studio.h"

namespace {

using pushtamp::ui::HeadlessDriver;
using pushtamp::ui::Studio;

struct Shared {
  std::unique_ptr<HeadlessDriver> driver;
  std::unique_ptr<Studio> studio;
};

Shared& Get() {
  static Shared s = [] {
    Shared x;
    pushtamp::ui::StudioConfig config = pushtamp::ui::DefaultStudioConfig();
    config.width_px = 1280;
    config.height_px = 720;
    x.driver = std::make_unique<HeadlessDriver>(config.width_px, config.height_px);
    x.studio = std::make_unique<Studio>(config);
    for (int i = 0; i < 3; ++i) x.driver->RunFrame(*x.studio);
    return x;
  }();
  return s;
}

// the default scene with every panel shown, mouse outside the display, the camera turning a
// little each frame so the 3d view is rendered every frame (as while orbiting or playing a plan)
void BM_StudioFrame1280x720(benchmark::State& state) {
  Shared& s = Get();
  for (auto _ : state) {
    s.studio->view_camera().yaw_rad += 1e-3;
    s.driver->RunFrame(*s.studio);
    glFinish();
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StudioFrame1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

// nothing changes: the 3d view's texture is reused, only the ui is drawn
void BM_StudioIdleFrame1280x720(benchmark::State& state) {
  Shared& s = Get();
  for (auto _ : state) {
    s.driver->RunFrame(*s.studio);
    glFinish();
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StudioIdleFrame1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

// the same with a push defined (grid, cells and arrow in 3d and in two panels), view rendered
void BM_StudioFrameWithPushCells(benchmark::State& state) {
  Shared& s = Get();
  s.studio->ClickCell(10, 3);
  s.studio->ClickCell(10, 12);
  for (auto _ : state) {
    s.studio->view_camera().yaw_rad += 1e-3;
    s.driver->RunFrame(*s.studio);
    glFinish();
  }
  s.studio->ClearCells();
}
BENCHMARK(BM_StudioFrameWithPushCells)->Unit(benchmark::kMillisecond)->UseRealTime();

// a frame plus reading the 1280 x 720 screenshot back
void BM_StudioFrameAndScreenshot(benchmark::State& state) {
  Shared& s = Get();
  for (auto _ : state) {
    s.studio->view_camera().yaw_rad += 1e-3;
    s.driver->RunFrame(*s.studio);
    benchmark::DoNotOptimize(s.driver->Screenshot());
  }
}
BENCHMARK(BM_StudioFrameAndScreenshot)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
