#pragma once

// what the pusher and hybrid panels show, as plain data in the shared state (no engine types:
// scripts and tests read it; the panels fill it from their background jobs' results)
#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ui/plan_backend.h"
#include "ui/push_backend.h"

namespace pushtamp::ui {

// one push a pusher proposes
struct Proposal {
  PushCells cells;
  double probability = 0.0;
  double value = std::nan("");  // the learned policy's value estimate (nan for the others)
  std::string why;
};

// a proposal run in a copy of the world: the push, its flags, the solver after it, the reward
struct PushPreview {
  PushOutcome push;
  bool solver_called = false;  // only after a valid push
  std::string solve_status;    // "SOLVED", "FAILED", "TIMEOUT" (or "-" when not called)
  bool solvable = false;
  float reward = 0.0F;         // r_v + r_s (paper eqs. 1-3)
  double solve_s = 0.0;
  long scene_version = -1;     // the scene it started from
  long id = 0;                 // which preview (each gets a new one)
};

struct PusherView {
  std::string kind = "learned";  // learned | random | heuristic
  std::string policy;            // learned: "" = the shipped model
  std::string status;            // what is loaded, or why not
  bool loaded = false;
  std::vector<Proposal> proposals;  // best first
  long proposals_version = -1;      // the scene version they were made for
  // p(start cell, end cell) over the grid's cells (index ix * ny + iy), cells x cells
  std::vector<float> joint;
  int cells = 0;
  std::string heat_source;  // how the heat map was made
  int selected = -1;        // the proposal being previewed / shown
  std::optional<PushPreview> preview;
  int applied = 0;          // proposals committed to the scene
  int request_preview = -1; // a proposal to preview as if clicked (scripts, benchmarks)
  // p(start) and p(end | start)
  float StartProbability(int cell) const;
  float EndProbability(int start_cell, int end_cell) const;
};

// what the solver is doing right now, shared between a worker and the ui thread
struct LiveSolver {
  std::vector<std::string> optimistic_plan, stream_plan, bindings;
  std::string progress;
  bool active = false;
  long version = 0;
};
class LiveSolverBox {
 public:
  void Set(LiveSolver live) {
    std::lock_guard<std::mutex> lock(mutex_);
    live.version = live_.version + 1;
    live_ = std::move(live);
  }
  void SetActive(bool active) {
    std::lock_guard<std::mutex> lock(mutex_);
    live_.active = active;
    ++live_.version;
  }
  LiveSolver Get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return live_;
  }

 private:
  mutable std::mutex mutex_;
  LiveSolver live_;
};

// one push of a hybrid run, for the timeline
struct HybridPush {
  PushCells cells;
  bool valid = false;
  std::string reason;
  std::string solve_status;  // the solver's verdict after it ("-" when not asked)
  float reward = 0.0F;
  cv::Mat objects_before, objects_after;
};

struct HybridView {
  bool started = false, running = false, playing = false;
  std::string next_stage = "-";  // what the next step does: solve, propose, push, execute, done
  std::string last_stage = "-";  // what the last step did
  std::string status = "-";      // IN_PROGRESS, SOLVED, FAILED, TIMEOUT
  std::string outcome;
  bool done = false, success = false;
  int steps = 0, solves = 0, blocks_on_plate = 0, num_blocks = 0;
  double elapsed_s = 0.0;
  std::vector<HybridPush> pushes;
  std::vector<Proposal> proposals;
  std::optional<PushCells> chosen;
  LiveSolver live;                    // the solver while it works (copied each frame)
  int live_frames_with_plan = 0;      // frames that showed an optimistic plan during a solve
  std::vector<std::string> stages;    // every stage stepped, in order
  // once the plan was executed: "success", a failure's name or "not_on_plate", and the failure as
  // the timeline names it ("unplanned_contact in place block_3 lower at 12.4 s"; "" for none)
  std::string execution_status, execution_failure;
};

}  // namespace pushtamp::ui
