#include "engine/execute/trace.h"

#include <algorithm>
#include <cmath>

#include "engine/common/error.h"

namespace pushtamp::execute {

namespace {
// simulated times this close count as the same moment (steps of 1/240 s add up with rounding)
constexpr double kSameTime_s = 1e-6;
}  // namespace

int ExecutionTrace::FrameAt(double t_s) const {
  if (frames.empty()) return -1;
  const auto after = std::upper_bound(frames.begin(), frames.end(), t_s + kSameTime_s,
                                      [](double t, const TraceFrame& f) { return t < f.t_s; });
  return std::max(0, static_cast<int>(after - frames.begin()) - 1);
}

const std::string& ExecutionTrace::PhaseOf(const TraceFrame& frame) const {
  static const std::string none;
  return frame.phase >= 0 && frame.phase < static_cast<int>(phases.size()) ? phases[frame.phase] : none;
}

int ExecutionTrace::BodyIndex(const std::string& name) const {
  const auto it = std::find(bodies.begin(), bodies.end(), name);
  return it == bodies.end() ? -1 : static_cast<int>(it - bodies.begin());
}

TraceRecorder::TraceRecorder(double rate_hz, const scene::Scene& scene) {
  if (!(rate_hz > 0.0)) throw Error("execute: a trace needs a rate above 0 Hz");
  trace_.rate_hz = rate_hz;
  period_s_ = 1.0 / rate_hz;
  for (const scene::Box& b : scene.blocks) trace_.bodies.push_back(b.name);
  for (const scene::Box& w : scene.walls) trace_.bodies.push_back(w.name);
}

TraceFrame TraceRecorder::Frame(const sim::World& world, const std::string& phase, int action) {
  TraceFrame f;
  f.t_s = world.time_s();
  f.q = world.robot_positions();
  f.X_WB.reserve(trace_.bodies.size());
  for (const std::string& name : trace_.bodies) f.X_WB.push_back(world.BodyPose(name));
  // phases are interned: a run names a few dozen, each for hundreds of steps
  if (last_phase_index_ < 0 || phase != last_phase_) {
    const auto it = std::find(trace_.phases.begin(), trace_.phases.end(), phase);
    last_phase_index_ = static_cast<int>(it - trace_.phases.begin());
    if (it == trace_.phases.end()) trace_.phases.push_back(phase);
    last_phase_ = phase;
  }
  f.phase = last_phase_index_;
  f.action = action;
  last_action_ = action;
  return f;
}

void TraceRecorder::Sample(const sim::World& world, const std::string& phase, int action) {
  const double t_s = world.time_s();
  if (t_s < next_s_ - kSameTime_s) return;
  trace_.frames.push_back(Frame(world, phase, action));
  // the next frame on the grid of periods after this one
  next_s_ = (std::floor(t_s / period_s_ + kSameTime_s) + 1.0) * period_s_;
}

void TraceRecorder::SampleNow(const sim::World& world, const std::string& phase, int action) {
  if (!trace_.frames.empty() && world.time_s() <= trace_.frames.back().t_s + kSameTime_s) return;
  trace_.frames.push_back(Frame(world, phase, action));
}

ExecutionTrace TraceRecorder::Finish(const sim::World& world, const std::vector<FailureEvent>& failures) {
  if (trace_.frames.empty() || world.time_s() > trace_.frames.back().t_s + kSameTime_s) {
    trace_.frames.push_back(Frame(world, last_phase_, last_action_));
  }
  if (!failures.empty()) {
    const double t_s = failures.front().t_s;
    trace_.failure_t_s = t_s;
    const auto at = std::lower_bound(trace_.frames.begin(), trace_.frames.end(), t_s - kSameTime_s,
                                     [](const TraceFrame& f, double t) { return f.t_s < t; });
    trace_.failure_frame = at == trace_.frames.end() ? static_cast<int>(trace_.frames.size()) - 1
                                                     : static_cast<int>(at - trace_.frames.begin());
  }
  return std::move(trace_);
}

}  // namespace pushtamp::execute
