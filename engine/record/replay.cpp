#include "engine/record/replay.h"

#include <algorithm>

#include "engine/common/error.h"

namespace pushtamp::record {

using nlohmann::json;

json ReplayReport::ToJson() const {
  json first = nullptr;
  if (first_mismatch > 0) first = {{"seq", first_mismatch}, {"what", first_mismatch_what}};
  return {{"file", file},
          {"steps", steps},
          {"recorded_steps", total_steps},
          {"reproduced", reproduced},
          {"mismatches", mismatches},
          {"first_mismatch", first},
          {"max_position_error_m", max_position_error_m},
          {"max_rotation_error_rad", max_rotation_error_rad},
          {"max_joint_error_rad", max_joint_error_rad},
          {"tolerance",
           {{"position_m", options.position_tolerance_m},
            {"rotation_rad", options.rotation_tolerance_rad},
            {"joint_rad", options.joint_tolerance_rad}}}};
}

Player::Player(Recording recording, const robot::RobotModel& model, ActionContext& context, const ReplayOptions& options)
    : recording_(std::move(recording)), model_(model), context_(context) {
  report_.file = recording_.file;
  report_.total_steps = static_cast<int>(recording_.actions.size());
  report_.options = options;
}

Player::~Player() = default;

StepStatus Player::initialize() {
  teleop_ = std::make_unique<teleop::Teleop>(model_, recording_.start, recording_.options);
  next_ = 0;
  return recording_.actions.empty() ? StepStatus::SOLVED : StepStatus::IN_PROGRESS;
}

StepStatus Player::step() {
  if (!teleop_) throw Error("replay: step() before initialize()");
  if (next_ < static_cast<int>(recording_.actions.size())) {
    const json& a = recording_.actions[next_];
    const int seq = next_ + 1;
    const std::string src = recording_.file + ": action " + std::to_string(seq);
    const teleop::MoveResult r = Apply(*teleop_, a.at("action"), src, context_);
    const teleop::SnapshotDifference d = teleop::Compare(teleop_->State(), recording_.snapshots[next_]);
    report_.max_position_error_m = std::max(report_.max_position_error_m, d.position_m);
    report_.max_rotation_error_rad = std::max(report_.max_rotation_error_rad, d.rotation_rad);
    report_.max_joint_error_rad = std::max(report_.max_joint_error_rad, d.joint_rad);
    std::string what;
    if (r.ok != a.at("ok").get<bool>()) {
      what = std::string("the action ") + (r.ok ? "succeeded" : "failed (" + r.reason + ")") + ", the recording says it " +
             (r.ok ? "failed" : "succeeded");
    } else if (!d.same_bodies) {
      what = "other bodies than recorded";
    } else if (!d.same_held) {
      what = "the hand holds another cube than recorded";
    } else if (!d.Within(report_.options.position_tolerance_m, report_.options.rotation_tolerance_rad,
                         report_.options.joint_tolerance_rad)) {
      what = d.worst + " is " + std::to_string(d.position_m) + " m / " + std::to_string(d.rotation_rad) +
             " rad / " + std::to_string(d.joint_rad) + " rad (joints) from the recorded state";
    }
    if (!what.empty()) {
      report_.reproduced = false;
      if (report_.mismatches++ == 0) {
        report_.first_mismatch = seq;
        report_.first_mismatch_what = a.at("action").value("type", std::string("?")) + ": " + what;
      }
    }
    ++next_;
    report_.steps = next_;
  }
  if (next_ < static_cast<int>(recording_.actions.size())) return StepStatus::IN_PROGRESS;
  return report_.reproduced ? StepStatus::SOLVED : StepStatus::FAILED;
}

ReplayReport Replay(const std::filesystem::path& path, const robot::RobotModel& model, ActionContext& context,
                    const ReplayOptions& options) {
  Player player(ReadRecording(path, model), model, context, options);
  StepStatus s = player.initialize();
  while (s == StepStatus::IN_PROGRESS) s = player.step();
  return player.report();
}

}  // namespace pushtamp::record
