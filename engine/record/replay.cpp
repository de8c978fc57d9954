#include "engine/record/replay.h"

#include <algorithm>
#include <map>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/record/bag.h"
#include "engine/record/recorder.h"

namespace pushtamp::record {

namespace {

using nlohmann::json;

// the json text of message k on a topic, parsed; errors name the file, topic and index
json ParseText(const std::string& file, const BagMessage& m, int index) {
  const std::string where = m.topic + " message " + std::to_string(index);
  if (m.type != "std_msgs/String") throw FileError(file, where + ": expected std_msgs/String, got " + m.type);
  try {
    json j = json::parse(m.text);
    if (!j.is_object()) throw FileError(file, where + ": expected a json object");
    return j;
  } catch (const json::parse_error& e) {
    throw FileError(file, where + ": not json: " + e.what());
  }
}

// message `seq` of a topic, in seq order 0.. or 1..
long long Seq(const JsonReader& r) { return r.Integer("seq"); }

}  // namespace

Recording ReadRecording(const std::filesystem::path& path, const robot::RobotModel& model) {
  Recording rec;
  rec.file = path.string();
  const std::string& file = rec.file;
  const std::vector<BagMessage> messages = ReadBag(path);
  std::map<long long, json> actions;
  std::map<long long, teleop::Snapshot> snapshots;
  int infos = 0, action_i = 0, scene_i = 0;
  for (const BagMessage& m : messages) {
    if (m.topic == kInfoTopic) {
      rec.info = ParseText(file, m, infos++);
    } else if (m.topic == kActionTopic) {
      const int i = action_i++;
      json a = ParseText(file, m, i);
      const std::string src = file + ": " + kActionTopic + " message " + std::to_string(i);
      const JsonReader r(a, "", src);
      const long long seq = Seq(r);
      r.Bool("ok");
      if (!r.Get("action").is_object()) throw FieldError(src, "action", "expected a json object");
      if (seq < 1 || !actions.emplace(seq, std::move(a)).second) throw FieldError(src, "seq", "duplicate or < 1");
    } else if (m.topic == kSceneTopic) {
      const int i = scene_i++;
      const json s = ParseText(file, m, i);
      const std::string src = file + ": " + kSceneTopic + " message " + std::to_string(i);
      const JsonReader r(s, "", src);
      const long long seq = Seq(r);
      teleop::Snapshot snap = teleop::SnapshotFromJson(r.Get("snapshot"), src + " snapshot");
      if (snap.q.size() != model.tree.num_positions()) {
        throw FieldError(src, "snapshot.q_rad", "expected " + std::to_string(model.tree.num_positions()) + " positions");
      }
      if (seq < 0 || !snapshots.emplace(seq, std::move(snap)).second) throw FieldError(src, "seq", "duplicate or < 0");
    } else if (m.topic == kJointTopic) {
      ++rec.joint_states;
    } else if (m.topic == kObservationTopic) {
      ++rec.observations;
    }
  }
  if (infos != 1) {
    throw FileError(file, "not a pushtamp recording: expected one " + std::string(kInfoTopic) + " message, found " +
                              std::to_string(infos));
  }
  const std::string info_src = file + ": " + kInfoTopic;
  const JsonReader info(rec.info, "", info_src);
  if (info.String("format") != "pushtamp-demo") throw FieldError(info_src, "format", "expected \"pushtamp-demo\"");
  if (info.Integer("version") != kFormatVersion) {
    throw FieldError(info_src, "version", "this build reads version " + std::to_string(kFormatVersion));
  }
  const json& names = info.Array("joint_names");
  bool same = static_cast<int>(names.size()) == model.tree.num_positions();
  for (int i = 0; same && i < model.tree.num_positions(); ++i) {
    same = names[i].is_string() && names[i].get<std::string>() == model.tree.position_joint(i).name;
  }
  if (!same) throw FieldError(info_src, "joint_names", "recorded with another robot than " + model.tree.name());
  rec.options = TeleopOptionsFromJson(info.Get("teleop_options"), info_src);
  // seq 0 .. n states, 1 .. n actions, none missing
  const long long n = static_cast<long long>(actions.size());
  if (snapshots.empty() || snapshots.begin()->first != 0) throw FileError(file, "no start state (/pushtamp/scene seq 0)");
  for (long long k = 1; k <= n; ++k) {
    if (!actions.count(k)) throw FileError(file, "action " + std::to_string(k) + " is missing (truncated recording?)");
    if (!snapshots.count(k)) throw FileError(file, "the state after action " + std::to_string(k) + " is missing (truncated recording?)");
  }
  if (static_cast<long long>(snapshots.size()) != n + 1) {
    throw FileError(file, std::to_string(snapshots.size()) + " states for " + std::to_string(n) + " actions");
  }
  rec.start = snapshots[0];
  for (long long k = 1; k <= n; ++k) {
    rec.actions.push_back(std::move(actions[k]));
    rec.snapshots.push_back(std::move(snapshots[k]));
  }
  return rec;
}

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
