#pragma once

// a run as bullet had it, sampled at a fixed simulated rate: the robot's measured joints (the
// fingers too) and every cube's and wall's pose, with the phase and plan step that ran. recorded
// only when asked (ExecuteConfig::trace_rate_hz > 0): the studio replays it in its 3d view
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/execute/failure.h"
#include "engine/scene/scene.h"
#include "engine/sim/world.h"

namespace pushtamp::execute {

// one moment of the run
struct TraceFrame {
  double t_s = 0.0;                     // simulated time
  Eigen::VectorXd q;                    // the robot's measured positions (the tree's, fingers included)
  std::vector<Eigen::Isometry3d> X_WB;  // every body of ExecutionTrace::bodies, in that order
  int phase = -1;                       // index into ExecutionTrace::phases
  int action = -1;                      // the plan step running (-1: none, e.g. the settle at the end)
};

struct ExecutionTrace {
  double rate_hz = 0.0;
  std::vector<std::string> bodies;  // the scene's cubes, then its walls
  std::vector<std::string> phases;  // "pick block_1 grasp", ... in the order they first ran
  // at rate_hz from the start, plus one at the step a failure happened (between two periods);
  // the last frame is the state at the end of the run (read back as the execution's scene_after),
  // less than a period after the one before it
  std::vector<TraceFrame> frames;
  // the first failure's simulated time, and the frame recorded at it (the first at or after it)
  // (-1: none failed)
  std::optional<double> failure_t_s;
  int failure_frame = -1;

  // the last frame at or before t_s (0 before the first; -1 when empty)
  int FrameAt(double t_s) const;
  // "" for a frame without a phase
  const std::string& PhaseOf(const TraceFrame& frame) const;
  // the index of body `name` in bodies, -1 if none
  int BodyIndex(const std::string& name) const;
};

// samples a world into a trace: a frame each time the simulated time reaches the next period
class TraceRecorder {
 public:
  TraceRecorder(double rate_hz, const scene::Scene& scene);
  // a frame when the world's time has reached the next one (cheap otherwise)
  void Sample(const sim::World& world, const std::string& phase, int action);
  // a frame now, between the periods (a failure's moment), unless the last frame is now
  void SampleNow(const sim::World& world, const std::string& phase, int action);
  // the trace with a last frame at the world's time (unless the last one is there) and the first
  // failure marked; once (the recorder is empty after)
  ExecutionTrace Finish(const sim::World& world, const std::vector<FailureEvent>& failures);

 private:
  TraceFrame Frame(const sim::World& world, const std::string& phase, int action);
  ExecutionTrace trace_;
  double period_s_ = 0.0;
  double next_s_ = 0.0;
  std::string last_phase_;
  int last_phase_index_ = -1, last_action_ = -1;
};

}  // namespace pushtamp::execute
