// the hybrid panel: the paper's loop (solve; while unsolvable: propose, push, solve; then
// execute) on a copy of the scene, one stage per Step on a worker thread, or played to the end;
// a timeline of the pushes with thumbnails; the solver's optimistic plan, stream plan and
// bindings while it works; once the plan was executed, its run as physics had it (the trace)
// plays in the 3d view, and a failed execution names its failure on the timeline
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "engine/hybrid/hybrid_planner.h"
#include "ui/engine_convert.h"
#include "ui/panel.h"
#include "ui/panels/pusher_world.h"

namespace pushtamp::ui {

namespace {

const char* kPushers[] = {"learned", "heuristic", "random", "none"};
// the execution's trace: one frame per drawn frame of the studio (60 Hz), played in real time
constexpr double kTraceRateHz = 60.0;

// one run: its world (own oracle and gl context), pusher and planner; used by one job at a time
struct HybridRun {
  std::shared_ptr<PusherWorld> world;
  std::unique_ptr<hybrid::HybridPlanner> planner;
  std::string pusher_kind;
};

// what the ui shows of a run, taken on the worker after a step
struct Snapshot {
  HybridView view;
  bool executed = false;  // this step ran the plan: its trace replaces the 3d view's plan
  scene::Scene scene_before_execute;
  Plan plan;
  ExecutedRun run;
};

Snapshot Take(const HybridRun& run, const std::string& last_stage, const scene::Scene* before_execute) {
  const hybrid::HybridPlanner& p = *run.planner;
  Snapshot s;
  HybridView& v = s.view;
  v.started = true;
  v.last_stage = last_stage;
  v.next_stage = hybrid::ToString(p.stage());
  v.status = ToString(p.status());
  v.outcome = p.outcome();
  v.done = p.status() != StepStatus::IN_PROGRESS;
  v.success = p.status() == StepStatus::SOLVED;
  v.solves = p.solves();
  v.blocks_on_plate = p.blocks_on_plate();
  v.num_blocks = static_cast<int>(p.scene().blocks.size());
  v.elapsed_s = p.elapsed_s();
  for (const pusher::EpisodePush& e : p.pushes()) {
    HybridPush h;
    h.cells = CellsOf(e.action);
    h.valid = e.valid;
    h.reason = e.reason;
    h.solve_status = e.solver_called ? ToString(e.solve_status) : "-";
    h.reward = e.reward;
    h.objects_before = e.objects_before.clone();
    h.objects_after = e.objects_after.clone();
    v.pushes.push_back(std::move(h));
  }
  for (const auto& q : p.proposals()) v.proposals.push_back(ProposalFrom(q));
  if (p.chosen()) v.chosen = CellsOf(*p.chosen());
  if (p.execution()) {
    const ExecutedRun executed = ExecutedRunFrom(*p.execution());
    v.execution_status = executed.status;
    v.execution_failure = executed.failure;
    if (before_execute) {
      s.executed = true;
      s.scene_before_execute = *before_execute;
      s.plan = PlanFromSolveResult(p.last_solve(), *run.world->world.model);
      s.run = executed;
    }
  }
  return s;
}

class HybridPanel : public Panel {
 public:
  const char* title() const override { return "Hybrid"; }
  const char* slot() const override { return "plan"; }

  void Draw(StudioState& s, JobQueue& jobs) override {
    HybridView& v = s.hybrid;
    const bool busy = jobs.busy("hybrid");
    v.running = busy;
    // the solver while it works
    if (busy) {
      v.live = live_->Get();
      if (v.live.active && !v.live.optimistic_plan.empty()) ++v.live_frames_with_plan;
    }
    if (!busy && v.playing) {
      if (v.done || !run_) {
        v.playing = false;
      } else {
        Step(s, jobs);
      }
    }
    DrawControls(s, jobs, busy);
    ImGui::Separator();
    if (!v.started) {
      ImGui::TextDisabled("Start runs the loop on a copy of the scene");
      return;
    }
    StatusText(s, !v.done || v.success,
               "next: " + v.next_stage + "   status " + v.status + "   " + std::to_string(v.solves) + " solve(s), " +
                   std::to_string(v.pushes.size()) + " push(es), " + std::to_string(v.elapsed_s).substr(0, 4) + " s");
    RecordWidget(s, "hybrid.status");
    if (!v.outcome.empty()) ImGui::TextWrapped("%s (%d of %d cubes on the plate)", v.outcome.c_str(), v.blocks_on_plate, v.num_blocks);
    if (busy && v.live.active) DrawLiveSolver(s, v.live);
    if (!v.proposals.empty() && !v.done) {
      ImGui::Text("proposals:");
      for (const Proposal& p : v.proposals) {
        const bool chosen = v.chosen && v.chosen->sx == p.cells.sx && v.chosen->sy == p.cells.sy &&
                            v.chosen->ex == p.cells.ex && v.chosen->ey == p.cells.ey;
        ImGui::Text("%s (%d,%d)->(%d,%d) p %.4f", chosen ? ">" : " ", p.cells.sx, p.cells.sy, p.cells.ex, p.cells.ey,
                    p.probability);
      }
    }
    DrawTimeline(s);
  }

 private:
  void DrawControls(StudioState& s, JobQueue& jobs, bool busy) {
    HybridView& v = s.hybrid;
    StudioState::HybridSettings& set = s.hybrid_settings;
    int kind = 0;
    for (int k = 0; k < 4; ++k) kind = set.pusher == kPushers[k] ? k : kind;
    ImGui::SetNextItemWidth(100);
    if (ImGui::Combo("pusher##hybrid", &kind, kPushers, 4)) set.pusher = kPushers[kind];
    RecordWidget(s, "hybrid.pusher");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(70);
    ImGui::InputDouble("budget s", &set.budget_s, 0, 0, "%.0f");
    set.budget_s = std::clamp(set.budget_s, 1.0, 3600.0);
    RecordWidget(s, "hybrid.budget");
    ImGui::BeginDisabled(busy);
    if (ImGui::Button("Start")) Start(s, jobs);
    RecordWidget(s, "hybrid.start", !busy);
    ImGui::EndDisabled();
    const bool can_step = !busy && run_ && v.started && !v.done;
    ImGui::SameLine();
    ImGui::BeginDisabled(!can_step);
    if (ImGui::Button("Step")) Step(s, jobs);
    ImGui::EndDisabled();
    RecordWidget(s, "hybrid.step", can_step);
    ImGui::SameLine();
    const bool can_play = run_ && v.started && !v.done;
    ImGui::BeginDisabled(!can_play);
    if (ImGui::Button(v.playing ? "Pause" : "Play")) v.playing = !v.playing;
    ImGui::EndDisabled();
    RecordWidget(s, "hybrid.play", can_play);
    ImGui::SameLine();
    ImGui::BeginDisabled(!busy);
    if (ImGui::Button("Cancel")) {
      v.playing = false;
      jobs.Cancel("hybrid");
    }
    ImGui::EndDisabled();
    RecordWidget(s, "hybrid.cancel", busy);
    if (busy) {
      ImGui::SameLine();
      ImGui::TextDisabled("%s...", v.next_stage.c_str());
    }
  }

  void DrawTimeline(StudioState& s) {
    const HybridView& v = s.hybrid;
    if (v.pushes.empty() && v.execution_status.empty()) return;
    DrawPushes(s);
    if (v.execution_status.empty()) return;
    // the plan's execution closes the timeline: its outcome, the failure with a jump to it
    ImGui::Text("%d. execution:", static_cast<int>(v.pushes.size() + 1));
    ImGui::SameLine();
    StatusText(s, v.execution_status == "success",
               v.execution_failure.empty() ? v.execution_status : "failed: " + v.execution_failure);
    RecordWidget(s, "hybrid.execution");
    const bool can_jump = s.plan.executed && s.plan.executed->failure_frame >= 0;
    if (can_jump) {
      if (ImGui::SmallButton("show failure")) s.JumpToFailure();
      RecordWidget(s, "hybrid.failure");
    }
  }

  void DrawPushes(StudioState& s) {
    const HybridView& v = s.hybrid;
    if (v.pushes.empty()) return;
    ImGui::Text("pushes:");
    RecordWidget(s, "hybrid.timeline");
    if (thumbs_.size() != 2 * v.pushes.size()) {
      thumbs_.resize(2 * v.pushes.size());
      for (size_t i = 0; i < v.pushes.size(); ++i) {
        thumbs_[2 * i] = std::make_unique<Texture>();
        thumbs_[2 * i]->Upload(v.pushes[i].objects_before);
        thumbs_[2 * i + 1] = std::make_unique<Texture>();
        thumbs_[2 * i + 1]->Upload(v.pushes[i].objects_after);
      }
    }
    const float tw = 48.0f;
    const perception::GridSpec& g = s.observation.object_grid;
    const float th = std::floor(tw * static_cast<float>((g.max_xy_m.x() - g.min_xy_m.x()) / (g.max_xy_m.y() - g.min_xy_m.y())));
    for (size_t i = 0; i < v.pushes.size(); ++i) {
      const HybridPush& p = v.pushes[i];
      ImGui::Image(thumbs_[2 * i]->imgui_id(), ImVec2(tw, th));
      ImGui::SameLine();
      ImGui::Image(thumbs_[2 * i + 1]->imgui_id(), ImVec2(tw, th));
      ImGui::SameLine();
      ImGui::BeginGroup();
      ImGui::Text("%d. (%d,%d)->(%d,%d)", static_cast<int>(i + 1), p.cells.sx, p.cells.sy, p.cells.ex, p.cells.ey);
      StatusText(s, p.valid, p.valid ? "valid, solver " + p.solve_status : "invalid: " + p.reason);
      ImGui::EndGroup();
    }
  }

  void Start(StudioState& s, JobQueue& jobs) {
    s.hybrid = HybridView{};
    s.hybrid.next_stage = "start";
    thumbs_.clear();
    const std::string kind = s.hybrid_settings.pusher;
    std::shared_ptr<PusherWorld> keep = run_ && run_->pusher_kind == kind ? run_->world : nullptr;
    auto run = std::make_shared<HybridRun>();
    run_ = run;
    const scene::Scene scene = s.scene;
    hybrid::HybridConfig config;
    config.trace_rate_hz = kTraceRateHz;
    config.budget_s = s.hybrid_settings.budget_s;
    config.max_pushes = s.hybrid_settings.max_pushes;
    std::shared_ptr<LiveSolverBox> live = live_;
    s.log.Info("hybrid: starting on a copy of the scene (" + kind + " pusher, " + std::to_string(config.budget_s).substr(0, 4) +
               " s budget)");
    JobQueue* queue = &jobs;  // outlives its jobs (it joins them)
    jobs.Submit("hybrid", [run, keep, kind, scene, config, live, queue](const CancelFlag& cancel) -> JobQueue::Apply {
      run->world = keep ? keep : MakePusherWorld(kind == "none" ? "random" : kind, "");
      run->pusher_kind = kind;
      run->planner = std::make_unique<hybrid::HybridPlanner>(*run->world->world.oracle,
                                                             kind == "none" ? nullptr : run->world->pusher.get(), config, 1);
      run->planner->set_solve_watcher([live, cancel, queue](const tamp::StreamSolver& solver) {
        LiveSolver l;
        l.active = true;
        l.optimistic_plan = solver.optimistic_plan();
        l.stream_plan = solver.stream_plan();
        l.bindings = solver.bindings();
        const tamp::Statistics& st = solver.statistics();
        l.progress = std::to_string(st.iterations) + " iterations, " + std::to_string(st.searches) + " searches";
        const bool has_plan = !l.optimistic_plan.empty();
        live->Set(std::move(l));
        // the live box holds an optimistic plan: a test may hold the solve here (JobQueue::SetAtPoint)
        if (has_plan) queue->AtPoint("hybrid", "optimistic plan");
        return !cancel.cancelled();
      });
      run->planner->initialize(scene);
      Snapshot snap = Take(*run, "start", nullptr);
      return [snap = std::move(snap)](StudioState& st) { Apply(st, snap); };
    });
  }

  void Step(StudioState&, JobQueue& jobs) {
    std::shared_ptr<HybridRun> run = run_;
    std::shared_ptr<LiveSolverBox> live = live_;
    jobs.Submit("hybrid", [run, live](const CancelFlag&) -> JobQueue::Apply {
      const std::string stage = hybrid::ToString(run->planner->stage());
      const bool executing = run->planner->stage() == hybrid::Stage::kExecute;
      const scene::Scene before = run->planner->scene();
      run->planner->step();
      live->SetActive(false);
      Snapshot snap = Take(*run, stage, executing ? &before : nullptr);
      return [snap = std::move(snap)](StudioState& st) { Apply(st, snap); };
    });
  }

  static void Apply(StudioState& s, const Snapshot& snap) {
    const bool playing = s.hybrid.playing;
    const int live_frames = s.hybrid.live_frames_with_plan;
    std::vector<std::string> stages = s.hybrid.stages;
    s.hybrid = snap.view;
    s.hybrid.playing = playing && !snap.view.done;
    s.hybrid.live_frames_with_plan = live_frames;
    stages.push_back(snap.view.last_stage);
    s.hybrid.stages = stages;
    s.log.Info("hybrid: " + snap.view.last_stage + " -> next " + snap.view.next_stage + " (" + snap.view.status + ")" +
               (snap.view.outcome.empty() ? "" : ": " + snap.view.outcome));
    if (snap.executed) {
      // the run's scene before its pick-and-place, and its execution (the physics) playing in the
      // 3d view; the planned trajectory is a click away in the plan panel
      const bool traced = !snap.run.frames.empty();
      s.SetScene(snap.scene_before_execute,
                 std::string("hybrid: the scene the pushes left; playing the final plan ") +
                     (traced ? "as executed (physics)" : "as planned (no trace)"),
                 false);
      s.ShowExecutedPlan(snap.plan, snap.run, true);
    }
  }

  std::shared_ptr<HybridRun> run_;
  std::shared_ptr<LiveSolverBox> live_ = std::make_shared<LiveSolverBox>();
  std::vector<std::unique_ptr<Texture>> thumbs_;
};

}  // namespace

std::unique_ptr<Panel> MakeHybridPanel() { return std::make_unique<HybridPanel>(); }

}  // namespace pushtamp::ui
