// the pusher and hybrid panels driven by headless scripts: proposals listed, one previewed in a
// copy of the world without touching the scene, then applied; a hybrid run stepped stage by
// stage to every cube on the plate, with the solver's optimistic plan shown while it solved.
// the background jobs run for real (engine/pusher, engine/hybrid on worker threads).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/scene/scene_json.h"
#include "ui/headless.h"
#include "ui/metrics_csv.h"
#include "ui/script.h"
#include "ui/studio.h"
#include "tests/support/test_support.h"
#include "tests/support/worker_gate.h"
#include "tests/ui/forwarding_plan_backend.h"
#include "tests/ui/ui_test_support.h"

namespace pushtamp::ui {
namespace {
using ui_tests::kScene;

namespace fs = std::filesystem;

struct Rig {
  std::unique_ptr<HeadlessDriver> driver;
  std::unique_ptr<Studio> studio;
  void Play(const std::string& json) {
    RunScript(ParseScript(nlohmann::json::parse(json), "workstation.json"), *driver, *studio);
  }
  void Frame() { driver->RunFrame(*studio); }
  // a click by hand (a script's click may wait for the job it starts), then the frame the panel
  // acts in
  void ClickByHand(const std::string& name) {
    Frame();
    const WidgetRect* w = studio->widgets().Find(name);
    ASSERT_NE(w, nullptr) << name;
    ASSERT_TRUE(w->enabled) << name;
    driver->MoveMouse(w->cx(), w->cy());
    Frame();
    driver->SetMouseButton(0, true);
    Frame();
    driver->SetMouseButton(0, false);
    Frame();
    Frame();
  }
};

// the shared rig, made by the first test that asks for it
std::unique_ptr<Rig>& RigSlot() {
  static std::unique_ptr<Rig> rig;
  return rig;
}

Rig& GetRig() {
  std::unique_ptr<Rig>& rig = RigSlot();
  if (!rig) {
    rig = std::make_unique<Rig>();
    const StudioConfig config = DefaultStudioConfig();
    rig->driver = std::make_unique<HeadlessDriver>(config.width_px, config.height_px);
    rig->studio = std::make_unique<Studio>(config, kScene);
  }
  return *rig;
}

// the shared studio is closed (its jobs cancelled and joined) when the tests end, before the
// process's exit handlers: libtorch, loaded after the rig was made, is torn down before a static
// rig would be, and a proposal still running on a worker (the panel proposes again after the last
// scene change of a test) then crashed inside it (seen under load: a segfault after PASSED)
class CloseRigAtEnd : public ::testing::Environment {
 public:
  void TearDown() override { RigSlot().reset(); }
};
[[maybe_unused]] ::testing::Environment* const kCloseRigAtEnd = ::testing::AddGlobalTestEnvironment(new CloseRigAtEnd);

bool SameBlocks(const scene::Scene& a, const scene::Scene& b) {
  if (a.blocks.size() != b.blocks.size()) return false;
  for (size_t i = 0; i < a.blocks.size(); ++i) {
    if (!a.blocks[i].p_WB.isApprox(b.blocks[i].p_WB, 1e-12)) return false;
  }
  return true;
}

// holds a job mid-way: the worker waits in Hold until the test opens the gate
using Gate = pushtamp::testing_support::WorkerGate;

#ifndef PUSHTAMP_TEST_UI_HAVE_PUSHER
// built without engine/pusher and engine/hybrid (PUSHTAMP_TEST_UI_HAVE_PUSHER unset: see
// tests/ui/CMakeLists.txt): the studio has neither panel and a script step aimed at one fails
// saying so; the test checks that much and ends as not run, so the absence shows in every run
void ExpectNoPusherPanels(Rig& r) {
  EXPECT_FALSE(r.studio->ShowPanel("Pusher"));
  EXPECT_FALSE(r.studio->ShowPanel("Hybrid"));
  try {
    r.Play(R"({"steps": [{"do": "pusher.select", "kind": "heuristic"}]})");
    ADD_FAILURE() << "pusher.select went through without a pusher panel";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no panel 'Pusher'"), std::string::npos) << e.what();
  }
}
#endif

TEST(Workstation, ProposalsArePreviewedWithoutChangingTheSceneThenApplied) {
  Rig& r = GetRig();
#ifndef PUSHTAMP_TEST_UI_HAVE_PUSHER
  ExpectNoPusherPanels(r);
  GTEST_SKIP() << "NOT RUN: built without engine/pusher and engine/hybrid (PUSHTAMP_UI_WITH_PUSHER)";
#endif
  r.Play(R"({"steps": [{"do": "load_scene", "path": ")" + kScene + R"("},
           {"do": "pusher.select", "kind": "learned", "timeout_s": 300},
           {"do": "pusher.propose", "timeout_s": 300}]})");
  const StudioState& s = r.studio->state();
  ASSERT_GE(s.pusher.proposals.size(), 3u);
  EXPECT_NE(s.pusher.status.find("pusher-5cubes.pt"), std::string::npos) << s.pusher.status;
  // best first, with the policy's probability and value; the heat map sums to 1 over start cells
  EXPECT_GE(s.pusher.proposals[0].probability, s.pusher.proposals[1].probability);
  EXPECT_GT(s.pusher.proposals[0].probability, 0.0);
  EXPECT_FALSE(std::isnan(s.pusher.proposals[0].value));
  ASSERT_EQ(s.pusher.cells, s.grid.nx * s.grid.ny);
  double total = 0.0;
  for (int c = 0; c < s.pusher.cells; ++c) total += s.pusher.StartProbability(c);
  EXPECT_NEAR(total, 1.0, 1e-3);
  const PushCells best = s.pusher.proposals[0].cells;
  const int start = best.sx * s.grid.ny + best.sy;
  EXPECT_GT(s.pusher.EndProbability(start, best.ex * s.grid.ny + best.ey), 0.0F);
  ASSERT_NE(r.studio->widgets().Find("pusher.heat"), nullptr);

  // the preview runs in a copy of the world: flags, verdict, reward; the scene stays as it was
  const scene::Scene before = s.scene;
  const long version = s.scene_version;
  r.Play(R"({"steps": [{"do": "pusher.preview", "index": 0, "timeout_s": 300}]})");
  ASSERT_TRUE(s.pusher.preview.has_value());
  const PushPreview& p = *s.pusher.preview;
  EXPECT_EQ(p.push.cells.sx, best.sx);
  EXPECT_EQ(p.push.cells.ey, best.ey);
  EXPECT_FALSE(p.push.valid_i.reason.empty());
  EXPECT_EQ(p.push.valid, p.push.valid_i.ok && p.push.valid_e.ok && p.push.valid_c.ok);
  EXPECT_EQ(p.solver_called, p.push.valid);
  // eqs. 1-3: -2 for an invalid push; 10 when the solver then solves; 0 otherwise
  EXPECT_FLOAT_EQ(p.reward, !p.push.valid ? -2.0F : p.solvable ? 10.0F : 0.0F);
  EXPECT_EQ(s.scene_version, version);
  EXPECT_TRUE(SameBlocks(s.scene, before));
  EXPECT_EQ(r.studio->num_pushes(), 0);
  ASSERT_NE(r.studio->widgets().Find("pusher.verdict"), nullptr);

  // apply commits exactly the previewed scene (and resets the preview: `p` dangles after it)
  const scene::Scene previewed = p.push.after;
  const bool previewed_valid = p.push.valid;
  r.Play(R"({"steps": [{"do": "pusher.apply"}, {"do": "frames", "count": 2}]})");
  EXPECT_FALSE(s.pusher.preview.has_value());
  EXPECT_EQ(r.studio->num_pushes(), 1);
  EXPECT_TRUE(SameBlocks(s.scene, previewed));
  if (previewed_valid) {
    EXPECT_FALSE(SameBlocks(s.scene, before));
  }
  // and undo in the push panel takes it back
  r.Play(R"({"steps": [{"do": "show_panel", "title": "Push grid"}, {"do": "undo_push"}]})");
  EXPECT_TRUE(SameBlocks(s.scene, before));
}

// a hybrid run's execution plays in the 3d view as physics had it: at the trace's last frame
// the view shows the scene the execution read back, mid-carry the held cube where bullet had it,
// between the pads; the planned trajectory is a click away and ends elsewhere (the plan's poses)
void ExpectTheExecutedPhysicsPlays(Rig& r) {
  StudioState& st = r.studio->state();
  ASSERT_TRUE(st.plan.executed.has_value());
  ASSERT_TRUE(st.plan.replaying_executed());
  const ExecutedRun& run = *st.plan.executed;
  ASSERT_GT(run.frames.size(), 60u);
  EXPECT_EQ(st.plan.total_steps(), static_cast<int>(run.frames.size()));
  r.Play(R"({"steps": [{"do": "show_panel", "title": "Plan"}]})");
  st.plan.playing = false;
  // the last frame: the execution's scene after, every cube
  st.StepPlan(st.plan.total_steps());
  r.Frame();
  const scene::Scene last = st.DisplayedScene();
  ASSERT_EQ(last.blocks.size(), run.scene_after.blocks.size());
  for (const scene::Box& b : run.scene_after.blocks) {
    const scene::Box* shown = last.FindBlock(b.name);
    ASSERT_NE(shown, nullptr) << b.name;
    EXPECT_LT((shown->p_WB - b.p_WB).norm(), 1e-9) << b.name;
    EXPECT_LT(shown->q_WB.angularDistance(b.q_WB), 1e-9) << b.name;
  }
  EXPECT_EQ(st.view_replay_label.rfind("executed (physics)", 0), 0u) << st.view_replay_label;
  // mid-carry to the plate: the cube where the trace has it, lifted, between the pads
  std::vector<int> carry;
  for (int k = 0; k < static_cast<int>(run.frames.size()); ++k) {
    const std::string& phase = run.PhaseOf(k);
    if (phase.rfind("place ", 0) == 0 && phase.size() > 6 && phase.compare(phase.size() - 6, 6, " carry") == 0) {
      carry.push_back(k);
    }
  }
  ASSERT_FALSE(carry.empty());
  const int mid = carry[carry.size() / 2];
  const std::string phase = run.PhaseOf(mid);
  const std::string cube = phase.substr(6, phase.size() - 12);  // "place <cube> carry"
  const int body = static_cast<int>(std::find(run.bodies.begin(), run.bodies.end(), cube) - run.bodies.begin());
  ASSERT_LT(body, static_cast<int>(run.bodies.size())) << cube;
  st.StepPlan(mid - st.plan.step);
  r.Frame();
  ASSERT_EQ(st.plan.step, mid);
  // kept: a pointer into the temporary DisplayedScene() would dangle
  const scene::Scene displayed = st.DisplayedScene();
  const scene::Box* held = displayed.FindBlock(cube);
  ASSERT_NE(held, nullptr);
  EXPECT_LT((held->p_WB - run.frames[mid].X_WB[body].translation()).norm(), 1e-9);
  EXPECT_GT(held->p_WB.z(), held->size_m.z() / 2.0 + 0.02);
  const Eigen::VectorXd q = st.DisplayedRobotPositions();
  EXPECT_TRUE(q.isApprox(run.frames[mid].q, 1e-12));
  EXPECT_LT((st.robot.ToolPose(q).inverse() * held->X_WB()).translation().norm(), 0.02);
  EXPECT_NEAR(q[st.robot.finger], held->size_m.y() / 2.0, 0.001);  // the fingers on the cube
  EXPECT_NE(st.view_replay_label.find(phase), std::string::npos) << st.view_replay_label;
  // the plan as planned: its own steps, its last one the plan's placed poses (not bullet's)
  r.ClickByHand("plan.replay.planned");
  ASSERT_FALSE(st.plan.replaying_executed());
  st.StepPlan(st.plan.total_steps());
  r.Frame();
  EXPECT_EQ(st.view_replay_label.rfind("planned", 0), 0u) << st.view_replay_label;
  double off_m = 0.0;
  const scene::Scene planned_end = st.DisplayedScene();
  for (const scene::Box& b : run.scene_after.blocks) {
    off_m = std::max(off_m, (planned_end.FindBlock(b.name)->p_WB - b.p_WB).norm());
  }
  EXPECT_GT(off_m, 1e-6);
  r.ClickByHand("plan.replay.executed");
  EXPECT_TRUE(st.plan.replaying_executed());
}

TEST(Workstation, HybridRunSteppedStageByStageEndsWithEveryCubeOnThePlate) {
  Rig& r = GetRig();
#ifndef PUSHTAMP_TEST_UI_HAVE_PUSHER
  ExpectNoPusherPanels(r);
  GTEST_SKIP() << "NOT RUN: built without engine/pusher and engine/hybrid (PUSHTAMP_UI_WITH_PUSHER)";
#endif
  // the learned pusher: the heuristic's four pushes press this scene's cubes into a clump whose
  // plan, run in physics, drags a pressed neighbour into the lifted cube (unplanned contact,
  // docs/execute.md); the learned one's single push leaves a scene the panda clears
  r.Play(R"({"steps": [{"do": "load_scene", "path": ")" + kScene + R"("},
           {"do": "hybrid.start", "pusher": "learned", "budget_s": 600, "timeout_s": 300}]})");
  const StudioState& s = r.studio->state();
  ASSERT_TRUE(s.hybrid.started);
  EXPECT_EQ(s.hybrid.next_stage, "solve");
  // the first time the solver has an optimistic plan, the run is held there (on its worker, in
  // the solve) until the panel has been seen to show it, whatever the machine's speed
  auto gate = std::make_shared<Gate>();
  r.studio->jobs().SetAtPoint([gate](const std::string& job, const std::string& point) {
    if (job == "hybrid" && point == "optimistic plan" && !gate->held) gate->Hold();
  });
  struct Release {
    Rig& r;
    std::shared_ptr<Gate> gate;
    ~Release() {
      gate->Open();
      r.studio->jobs().SetAtPoint(nullptr);
    }
  } release{r, gate};
  const scene::Scene initial = s.scene;
  // one stage per step until the run ends (the interlock needs at least one push); clicked by
  // hand, as a script's hybrid.step would wait for the held job
  int steps = 0;
  bool seen_held = false;
  while (!s.hybrid.done && steps < 40) {
    const std::string next = s.hybrid.next_stage;
    r.ClickByHand("hybrid.step");
    if (HasFatalFailure()) return;
    ++steps;
    const auto start = std::chrono::steady_clock::now();
    while (r.studio->jobs().busy("hybrid")) {
      ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(300)) << "the hybrid step " << next;
      if (gate->held && !seen_held) {
        // held with the plan in the live box: every frame shows it
        seen_held = true;
        const int before = s.hybrid.live_frames_with_plan;
        for (int k = 0; k < 3; ++k) r.Frame();
        EXPECT_EQ(s.hybrid.live_frames_with_plan, before + 3) << "stage " << next;
        const WidgetRect* shown = r.studio->widgets().Find("live.optimistic_plan");
        ASSERT_NE(shown, nullptr) << "the hybrid panel draws no live optimistic plan while the solve is held";
        EXPECT_TRUE(shown->enabled) << "the live optimistic plan is empty while the solver has one";
        gate->Open();
      }
      // at most 20 frames a second while the worker works (as a script's waiting frames)
      r.Frame();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    r.Frame();
    EXPECT_EQ(s.hybrid.last_stage, next);
  }
  ASSERT_TRUE(s.hybrid.done);
  EXPECT_TRUE(seen_held) << "no solve of the run had an optimistic plan";
  EXPECT_TRUE(s.hybrid.success) << s.hybrid.outcome;
  EXPECT_EQ(s.hybrid.blocks_on_plate, static_cast<int>(initial.blocks.size())) << s.hybrid.outcome;
  EXPECT_EQ(s.hybrid.num_blocks, static_cast<int>(initial.blocks.size()));
  EXPECT_GE(s.hybrid.pushes.size(), 1u);
  EXPECT_EQ(s.hybrid.stages.front(), "start");
  EXPECT_EQ(s.hybrid.stages.back(), "execute");
  // the final plan plays in the 3d view over the scene the pushes left
  EXPECT_FALSE(r.studio->plan().actions.empty());
  EXPECT_TRUE(r.studio->playing());
  EXPECT_FALSE(SameBlocks(s.scene, initial));
  r.Play(R"({"steps": [{"do": "wait_idle", "timeout_s": 60}]})");
  EXPECT_EQ(s.hybrid.execution_status, "success");
  EXPECT_EQ(s.hybrid.execution_failure, "");
  ExpectTheExecutedPhysicsPlays(r);
}

// a run whose execution fails (one 3 kg cube at friction 0.1: the pads hold 2 x 0.1 x 70 N = 14 N
// of its 29 N) names its failure on the timeline, and the 3d view jumps to the failure's frame
TEST(Workstation, AFailedExecutionIsNamedOnTheTimelineAndShownAtItsFrame) {
  Rig& r = GetRig();
#ifndef PUSHTAMP_TEST_UI_HAVE_PUSHER
  ExpectNoPusherPanels(r);
  GTEST_SKIP() << "NOT RUN: built without engine/pusher and engine/hybrid (PUSHTAMP_UI_WITH_PUSHER)";
#endif
  scene::Scene slippery = scene::LoadScene(kScene);
  slippery.blocks.resize(1);
  slippery.blocks[0].p_WB.head<2>() = Eigen::Vector2d(0.5, 0.0);
  slippery.blocks[0].mass_kg = 3.0;
  slippery.blocks[0].friction = 0.1;
  const std::string path = (ui_tests::TempDir() / "slippery.json").string();
  scene::SaveScene(slippery, path);
  r.Play(R"({"steps": [{"do": "load_scene", "path": ")" + path + R"("},
           {"do": "hybrid.start", "pusher": "none", "budget_s": 300, "timeout_s": 300},
           {"do": "hybrid.play", "timeout_s": 300}, {"do": "frames", "count": 2}]})");
  StudioState& s = r.studio->state();
  ASSERT_TRUE(s.hybrid.done);
  EXPECT_FALSE(s.hybrid.success);
  ASSERT_EQ(s.hybrid.stages.back(), "execute") << s.hybrid.outcome;
  const std::string& status = s.hybrid.execution_status;
  EXPECT_TRUE(status == "slip" || status == "dropped") << status;
  // e.g. "dropped in pick block_0 lift at 3.6 s"
  const std::string& named = s.hybrid.execution_failure;
  EXPECT_EQ(named.rfind(s.hybrid.execution_status + " in ", 0), 0u) << named;
  EXPECT_NE(named.find(" block_0 "), std::string::npos) << named;
  EXPECT_NE(named.find(" at "), std::string::npos) << named;
  ASSERT_NE(r.studio->widgets().Find("hybrid.execution"), nullptr);
  ASSERT_TRUE(s.plan.executed.has_value());
  const ExecutedRun& run = *s.plan.executed;
  ASSERT_GE(run.failure_frame, 0);
  EXPECT_EQ(named, run.failure);
  EXPECT_EQ(run.failure.find(run.PhaseOf(run.failure_frame)), s.hybrid.execution_status.size() + 4) << run.failure;
  // the jump: paused at the failure's frame, the cube out of its place in the hand
  r.ClickByHand("hybrid.failure");
  EXPECT_FALSE(s.plan.playing);
  EXPECT_EQ(s.plan.step, run.failure_frame);
  EXPECT_TRUE(s.plan.replaying_executed());
  r.Frame();
  EXPECT_NE(s.view_replay_label.find(run.PhaseOf(run.failure_frame) + "  (the failure)"), std::string::npos)
      << s.view_replay_label;
  r.Play(R"({"steps": [{"do": "wait_idle", "timeout_s": 60}]})");
}

// the engine's plan backend, paused at the start of the step after the first one that left an
// optimistic plan (so that plan has been handed to the panel) until the gate opens: the panel
// must show it while the solve waits, whatever the machine's speed (a 0.1 s solve may otherwise
// end before a frame sees it)
class GatedPlanBackend : public ui_tests::ForwardingPlanBackend {
 public:
  GatedPlanBackend(std::unique_ptr<PlanBackend> inner, std::shared_ptr<Gate> gate)
      : ForwardingPlanBackend(std::move(inner)), gate_(std::move(gate)) {}
  bool Step() override {
    if (hold_next_) {
      hold_next_ = false;
      gate_->Hold();
    }
    const bool done = ForwardingPlanBackend::Step();
    std::vector<std::string> optimistic, stream, bindings;
    Introspect(&optimistic, &stream, &bindings);
    if (!optimistic.empty() && !gate_->held) hold_next_ = true;
    return done;
  }

 private:
  std::shared_ptr<Gate> gate_;
  bool hold_next_ = false;
};

// the plan panel's solve runs on a worker: frames keep coming and the live solver is shown
TEST(Workstation, PlanSolveRunsInTheBackgroundAndShowsTheOptimisticPlan) {
#ifndef PUSHTAMP_TEST_UI_HAVE_TAMP
  ASSERT_FALSE(GetRig().studio->plan_backend().available());
  return;
#endif
  // a studio of its own over the gated backend
  auto gate = std::make_shared<Gate>();
  const StudioConfig config = DefaultStudioConfig();
  Rig r;
  r.driver = std::make_unique<HeadlessDriver>(config.width_px, config.height_px);
  r.studio = std::make_unique<Studio>(config, kScene, MakePushBackend, [gate](const robot::RobotModel& robot) {
    return std::make_unique<GatedPlanBackend>(MakePlanBackend(robot), gate);
  });
  // whatever happens below, the worker is let go before the studio joins it
  struct OpenAtExit {
    std::shared_ptr<Gate> gate;
    ~OpenAtExit() { gate->Open(); }
  } open_at_exit{gate};
  r.Play(R"({"steps": [{"do": "generate", "generator": "uniform", "blocks": 4, "seed": 1},
           {"do": "show_panel", "title": "Plan"}, {"do": "click", "widget": "plan.solve"}]})");
  // frames go on while the solver works, up to the pause with an optimistic plan
  const auto start = std::chrono::steady_clock::now();
  int frames = 0;
  while (!gate->held && r.studio->solving() &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(120)) {
    r.Play(R"({"steps": [{"do": "frames", "count": 1}]})");
    ++frames;
  }
  ASSERT_TRUE(gate->held) << "the solve ended (or took 120 s) without a step after an optimistic plan";
  ASSERT_TRUE(r.studio->solving());
  r.Play(R"({"steps": [{"do": "frames", "count": 2}]})");
  const WidgetRect* shown = r.studio->widgets().Find("live.optimistic_plan");
  ASSERT_NE(shown, nullptr) << "the plan panel draws no live optimistic plan while solving";
  EXPECT_TRUE(shown->enabled) << "the live optimistic plan is empty while the solver has one";
  // let it finish: the plan arrives
  gate->Open();
  while (r.studio->solving() && std::chrono::steady_clock::now() - start < std::chrono::seconds(240)) {
    r.Play(R"({"steps": [{"do": "frames", "count": 1}]})");
  }
  ASSERT_FALSE(r.studio->solving());
  ASSERT_FALSE(r.studio->plan().actions.empty()) << r.studio->plan().summary;
}

TEST(Workstation, TrainingMonitorReadsAGrowingMetricsFile) {
  Rig& r = GetRig();
  const fs::path dir = testing_support::ProcessTempDir("pushtamp_ui_monitor_");
  const fs::path csv = dir / "metrics.csv";
  {
    std::ofstream out(csv);
    out << "update,global_step,mean_return,success_rate\n1,100,-3.0,0.5\n2,200,-2.0,0.6\n3,300";
  }
  r.Play(R"({"steps": [{"do": "monitor.open", "path": ")" + csv.string() + R"("}, {"do": "frames", "count": 2}]})");
  ASSERT_NE(r.studio->widgets().Find("monitor.plot.mean_return"), nullptr);
  // what the panel shows: the unfinished row is left out
  const StudioState& s = r.studio->state();
  ASSERT_TRUE(s.metrics);
  ASSERT_EQ(s.metrics->rows(), 2);
  EXPECT_FLOAT_EQ(s.metrics->columns[s.metrics->Find("success_rate")].back(), 0.6F);
  ASSERT_NE(r.studio->widgets().Find("monitor.rows"), nullptr);
  {
    std::ofstream out(csv, std::ios::app);
    out << ",-1.0,0.7\n4,400,0.5,0.9\n";
  }
  // the panel stats the file every 0.5 s of studio time (40 frames: 0.67 s) and reads it again
  r.Play(R"({"steps": [{"do": "frames", "count": 40}, {"do": "wait_idle", "timeout_s": 10}]})");
  ASSERT_TRUE(s.metrics);
  const MetricsTable& t = *s.metrics;
  ASSERT_EQ(t.rows(), 4);
  EXPECT_FLOAT_EQ(t.columns[t.Find("mean_return")][2], -1.0F);
  EXPECT_FLOAT_EQ(t.columns[t.Find("success_rate")].back(), 0.9F);
  EXPECT_THROW(ReadMetricsCsv(dir / "missing.csv"), Error);
}

}  // namespace
}  // namespace pushtamp::ui
