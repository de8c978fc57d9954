#include "engine/record/recorder.h"

#include <chrono>
#include <cmath>

#include <opencv2/core.hpp>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/perception/observer.h"

namespace pushtamp::record {

namespace {

using nlohmann::json;

// the largest distance any block or wall moved between two scenes (the same bodies)
double LargestMove(const scene::Scene& a, const scene::Scene& b) {
  double d = 0.0;
  auto boxes = [&](const std::vector<scene::Box>& x, const std::vector<scene::Box>& y) {
    if (x.size() != y.size()) {
      d = INFINITY;
      return;
    }
    for (size_t i = 0; i < x.size(); ++i) {
      // a point at the box's corner moves by at most |dp| + angle * half-diagonal
      const double r = x[i].size_m.norm() / 2.0;
      d = std::max(d, (x[i].p_WB - y[i].p_WB).norm() + x[i].q_WB.angularDistance(y[i].q_WB) * r);
    }
  };
  boxes(a.blocks, b.blocks);
  boxes(a.walls, b.walls);
  return d;
}

// a 0 / 1 image as 0 / 255 mono8 bytes, so viewers show it
std::vector<std::uint8_t> Mono8(const cv::Mat& binary) {
  std::vector<std::uint8_t> out(static_cast<size_t>(binary.rows) * binary.cols);
  for (int r = 0; r < binary.rows; ++r) {
    for (int c = 0; c < binary.cols; ++c) out[static_cast<size_t>(r) * binary.cols + c] = binary.at<std::uint8_t>(r, c) ? 255 : 0;
  }
  return out;
}

}  // namespace

Recorder::Recorder(const std::filesystem::path& path, teleop::Teleop& teleop, ActionContext& context,
                   ObserveFn observe, const RecorderOptions& options)
    : writer_(path, options.compression), teleop_(teleop), context_(context), observe_(std::move(observe)), options_(options) {
  teleop_.Rebase();
  t0_s_ = options_.start_stamp_s > 0.0
              ? options_.start_stamp_s
              : std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  t0_s_ -= teleop_.time_s();
  json names = json::array();
  for (int i = 0; i < teleop_.model().tree.num_positions(); ++i) names.push_back(teleop_.model().tree.position_joint(i).name);
  const json info = {{"format", "pushtamp-demo"},
                     {"version", kFormatVersion},
                     {"robot", teleop_.model().tree.name()},
                     {"tool_link", teleop_.model().tool_link},
                     {"joint_names", names},
                     {"time_step_s", teleop_.world().options().time_step_s},
                     {"teleop_options", ToJson(teleop_.options())},
                     {"topics",
                      {{"actions", kActionTopic}, {"scene", kSceneTopic}, {"joint_states", kJointTopic},
                       {"observation", kObservationTopic}, {"observation_bin", kBinObservationTopic}}}};
  writer_.WriteText(kInfoTopic, Stamp(), info.dump());
  WriteState();
}

Recorder::~Recorder() = default;

double Recorder::Stamp() {
  // strictly increasing, so the bag's time order is the recording's order
  const double t = std::max(t0_s_ + teleop_.time_s(), last_stamp_s_ + 1e-6);
  last_stamp_s_ = t;
  return t;
}

void Recorder::WriteState() {
  const teleop::Snapshot s = teleop_.State();
  const double t = Stamp();
  writer_.WriteText(kSceneTopic, t, json{{"seq", seq_}, {"snapshot", teleop::ToJson(s)}}.dump());
  std::vector<std::string> names;
  std::vector<double> positions;
  for (int i = 0; i < s.q.size(); ++i) {
    names.push_back(teleop_.model().tree.position_joint(i).name);
    positions.push_back(s.q[i]);
  }
  writer_.WriteJointState(kJointTopic, t, names, positions);
  if (observe_ && (!observed_ || LargestMove(s.scene, last_observed_) > options_.observe_change_m)) {
    const perception::Observation o = observe_(s.scene);
    const std::vector<std::uint8_t> objects = Mono8(o.objects), bin = Mono8(o.bin);
    writer_.WriteMono8(kObservationTopic, t, o.objects.rows, o.objects.cols, objects.data(), "bin_interior");
    writer_.WriteMono8(kBinObservationTopic, t, o.bin.rows, o.bin.cols, bin.data(), "bin_outer");
    last_observed_ = s.scene;
    observed_ = true;
  }
}

teleop::MoveResult Recorder::Apply(const json& action) {
  const teleop::MoveResult r = record::Apply(teleop_, action, source(), context_);
  RecordApplied(action, r);
  return r;
}

void Recorder::RecordApplied(const json& action, const teleop::MoveResult& r) { Record(action, r); }

void Recorder::RecordOutcome(const json& action, const teleop::MoveResult& r, const teleop::Snapshot& after) {
  // the state from elsewhere becomes the teleop's (the same bits replay will compare against)
  teleop_.Reset(after);
  Record(action, r);
}

void Recorder::Record(const json& action, const teleop::MoveResult& r) {
  ++seq_;
  const json a = {{"seq", seq_},       {"action", action},  {"ok", r.ok},
                  {"reason", r.reason}, {"steps", r.steps}, {"t_s", teleop_.time_s()}};
  writer_.WriteText(kActionTopic, Stamp(), a.dump());
  WriteState();
}

void Recorder::Close() { writer_.Close(); }

}  // namespace pushtamp::record
