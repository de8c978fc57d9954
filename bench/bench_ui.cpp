// frame time of the studio's whole ui, headless at 1280 x 720 (docs/benchmarks/ui.md):
// imgui frame + the 3d view rendered into its texture + the ui drawn, finished with glFinish
#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <vector>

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

// frame times while a push preview (pusher panel: the shipped policy's proposals run in a copy of
// the world on a worker) and a plan solve (plan panel, worker) run in the background, the 3d view
// re-rendered every frame. the default scene (interlock, 5 blocks) is not solvable without a push,
// so the solve runs to its time limit; a finished preview is followed at once by the next one.
// reports the median and 95th percentile frame time over 300 frames (target 33 / 50 ms)
namespace {
// this thread's cpu time and time spent runnable but waiting for a cpu, in ms (linux schedstat):
// a slow frame's wall time minus both is time it was blocked (a lock, a fence, a join)
struct SchedStat {
  double cpu_ms = 0.0, runqueue_ms = 0.0;
};
SchedStat ReadSchedStat() {
  std::ifstream in("/proc/thread-self/schedstat");
  double cpu_ns = 0.0, wait_ns = 0.0;
  in >> cpu_ns >> wait_ns;
  return {cpu_ns * 1e-6, wait_ns * 1e-6};
}
}  // namespace

void BM_StudioFrameWithBackgroundWork(benchmark::State& state) {
  Shared& s = Get();
  pushtamp::ui::StudioState& st = s.studio->state();
  s.studio->ShowPanel("Pusher");
  // load the pusher and propose (on workers) before timing. this is the studio's start-up as a
  // user sees it (the panel says "loading..."): reported apart, with its slowest frame, so a
  // frame that waits on the loading shows here and not hidden in the set-up
  const auto load_start = std::chrono::steady_clock::now();
  double load_max_ms = 0.0;
  int load_frames = 0;
  for (int i = 0; i < 20000 && (st.pusher.proposals.empty() || !s.studio->jobs().idle()); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    s.driver->RunFrame(*s.studio);
    glFinish();
    load_max_ms = std::max(load_max_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++load_frames;
  }
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
  std::vector<double> frame_ms;
  double slowest_ms = 0.0;
  SchedStat slowest;
  int previews = 0, solves = 0, k = 0;
  long last_preview = -1;
  for (auto _ : state) {
    frame_ms.clear();
    for (int f = 0; f < 300; ++f) {
      if (!s.studio->solving()) solves += st.SolvePlan() ? 1 : 0;
      if (!s.studio->jobs().busy("pusher") && !st.pusher.proposals.empty()) {
        if (st.pusher.preview && st.pusher.preview->id != last_preview) {
          last_preview = st.pusher.preview->id;
          ++previews;
        }
        if (!st.pusher.preview || st.pusher.preview->id == last_preview) {
          st.pusher.request_preview = k++ % static_cast<int>(st.pusher.proposals.size());
        }
      }
      const SchedStat before = ReadSchedStat();
      const auto t0 = std::chrono::steady_clock::now();
      s.studio->view_camera().yaw_rad += 1e-3;
      s.driver->RunFrame(*s.studio);
      glFinish();
      frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      const SchedStat after = ReadSchedStat();
      if (frame_ms.back() > slowest_ms) {
        slowest_ms = frame_ms.back();
        slowest = {after.cpu_ms - before.cpu_ms, after.runqueue_ms - before.runqueue_ms};
      }
    }
  }
  // the slowest frame: on the cpu, waiting for one, and the rest blocked
  state.counters["max_frame_cpu_ms"] = slowest.cpu_ms;
  state.counters["max_frame_runqueue_ms"] = slowest.runqueue_ms;
  state.counters["max_frame_blocked_ms"] = slowest_ms - slowest.cpu_ms - slowest.runqueue_ms;
  // which frame was the slowest (0 = the first timed one), and how many took over 100 ms
  state.counters["max_frame"] =
      static_cast<double>(std::max_element(frame_ms.begin(), frame_ms.end()) - frame_ms.begin());
  state.counters["frames_over_100ms"] =
      static_cast<double>(std::count_if(frame_ms.begin(), frame_ms.end(), [](double ms) { return ms > 100.0; }));
  std::sort(frame_ms.begin(), frame_ms.end());
  state.counters["median_ms"] = frame_ms[frame_ms.size() / 2];
  state.counters["p95_ms"] = frame_ms[frame_ms.size() * 95 / 100];
  state.counters["max_ms"] = frame_ms.back();
  state.counters["load_s"] = load_s;  // the pusher loaded and its first proposals shown
  state.counters["load_frames"] = load_frames;
  state.counters["load_max_frame_ms"] = load_max_ms;
  state.counters["previews_done"] = previews;
  state.counters["solves_started"] = solves;
  s.studio->CancelSolve();
}
BENCHMARK(BM_StudioFrameWithBackgroundWork)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
