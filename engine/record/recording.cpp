#include "engine/record/recording.h"

#include <map>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/record/bag.h"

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
  } catch (const json::exception& e) {
    // a syntax error, and also a number beyond double's range (out_of_range)
    throw FileError(file, where + ": not json: " + e.what());
  }
}

// an integer field within [lo, hi] (checked before the cast to int)
int Bounded(const JsonReader& r, const std::string& key, long long lo, long long hi) {
  const long long v = r.Integer(key);
  if (v < lo || v > hi) {
    throw FieldError(r.source(), r.Child(key), "expected " + std::to_string(lo) + " .. " + std::to_string(hi));
  }
  return static_cast<int>(v);
}

// a number field within [lo, hi]
double Within(const JsonReader& r, const std::string& key, double lo, double hi, const char* range) {
  const double v = r.Number(key);
  if (!(v >= lo && v <= hi)) throw FieldError(r.source(), r.Child(key), std::string("expected ") + range);
  return v;
}

// message `seq` of a topic, in seq order 0.. or 1..
long long Seq(const JsonReader& r) { return r.Integer("seq"); }

}  // namespace

json ToJson(const teleop::TeleopOptions& o) {
  return {{"speed_fraction", o.speed_fraction},       {"settle_steps", o.settle_steps},
          {"max_ik_joint_step_rad", o.max_ik_joint_step_rad}, {"min_pad_overlap_m", o.min_pad_overlap_m},
          {"open_finger_m", o.open_finger_m},         {"release_settle_s", o.release_settle_s},
          {"collision_force_n", o.collision_force_n},
          {"ik", {{"max_attempts", o.ik.max_attempts}, {"max_iterations", o.ik.max_iterations},
                  {"position_tolerance_m", o.ik.position_tolerance_m},
                  {"rotation_tolerance_rad", o.ik.rotation_tolerance_rad},
                  {"rotation_weight_m_per_rad", o.ik.rotation_weight_m_per_rad}, {"seed", o.ik.seed}}}};
}

teleop::TeleopOptions TeleopOptionsFromJson(const json& j, const std::string& source) {
  const JsonReader r(j, "teleop_options", source);
  teleop::TeleopOptions o;
  // bounded: a replay moves the arm and settles over as many steps as these ask for
  o.speed_fraction = Within(r, "speed_fraction", 0.001, 1.0, "0.001 .. 1");
  o.settle_steps = Bounded(r, "settle_steps", 0, 240 * 3600);
  o.max_ik_joint_step_rad = r.Positive("max_ik_joint_step_rad");
  o.min_pad_overlap_m = r.NonNegative("min_pad_overlap_m");
  o.open_finger_m = r.NonNegative("open_finger_m");
  o.release_settle_s = Within(r, "release_settle_s", 0.0, 3600.0, "0 .. 3600 s");
  o.collision_force_n = Within(r, "collision_force_n", 0.0, 1e4, "0 .. 10000 N");
  const JsonReader ik = r.Object("ik");
  o.ik.max_attempts = Bounded(ik, "max_attempts", 1, 1000);
  o.ik.max_iterations = Bounded(ik, "max_iterations", 1, 100000);
  o.ik.position_tolerance_m = ik.Positive("position_tolerance_m");
  o.ik.rotation_tolerance_rad = ik.Positive("rotation_tolerance_rad");
  o.ik.rotation_weight_m_per_rad = ik.Positive("rotation_weight_m_per_rad");
  o.ik.seed = static_cast<std::uint64_t>(ik.Integer("seed"));
  return o;
}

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
  const long long version = info.Integer("version");
  if (version == 1) {
    throw FieldError(info_src, "version",
                     "version 1 was recorded with the kinematic teleop (links placed, the cube attached); this "
                     "build's teleop is physical and reads version " + std::to_string(kFormatVersion) +
                         ": record the demo again");
  }
  if (version != kFormatVersion) {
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

}  // namespace pushtamp::record
