// writes tests/fuzz/corpus/recording/ from a recording of `pushtamp teleop --record` (one or two
// actions keep it small): the recording as it is, the same uncompressed without its joint states
// (so mutations reach the json), and near-misses of it, each uncompressed. built on demand only:
//   ninja -C build fuzz_recording_corpus
//   build/tests/fuzz/fuzz_recording_corpus REC.bag tests/fuzz/corpus/recording
// the seeds' recording (demo bag version 2, the physical teleop):
//   build/app/pushtamp scene --generate uniform --blocks 1 --seed 2 --out S.json
//   echo '{"type": "gripper", "finger_m": 0.04}' > A.jsonl
//   build/app/pushtamp teleop S.json --script A.jsonl --record REC.bag
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/record/bag.h"
#include "engine/record/recording.h"

namespace {

using namespace pushtamp;
using nlohmann::json;
namespace fs = std::filesystem;

// the messages of `from` that `edit` keeps (and perhaps changes), joint states left out
void Variant(const fs::path& from, const fs::path& to, const std::function<bool(record::BagMessage&, json&)>& edit) {
  record::BagWriter w(to, record::BagCompression::kNone);
  for (record::BagMessage m : record::ReadBag(from)) {
    if (m.type != "std_msgs/String") continue;
    json j = json::parse(m.text);
    if (!edit(m, j)) continue;
    w.WriteText(m.topic, m.stamp_s, j.dump());
  }
  w.Close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s RECORDING.bag OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    const fs::path from = argv[1], out = argv[2];
    fs::create_directories(out);
    fs::copy_file(from, out / "recording-lz4.bag", fs::copy_options::overwrite_existing);
    const std::string info = record::kInfoTopic, actions = record::kActionTopic, scenes = record::kSceneTopic;
    Variant(from, out / "recording-none.bag", [](record::BagMessage&, json&) { return true; });
    // the kinematic teleop's version (its own error) and one this build does not know
    Variant(from, out / "near-version-1.bag", [&](record::BagMessage& m, json& j) {
      if (m.topic == info) j["version"] = 1;
      return true;
    });
    Variant(from, out / "near-version-next.bag", [&](record::BagMessage& m, json& j) {
      if (m.topic == info) j["version"] = record::kFormatVersion + 1;
      return true;
    });
    Variant(from, out / "near-no-start-state.bag", [&](record::BagMessage& m, json& j) {
      return !(m.topic == scenes && j["seq"] == 0);
    });
    Variant(from, out / "near-action-unknown-type.bag", [&](record::BagMessage& m, json& j) {
      if (m.topic == actions) j["action"]["type"] = "fly";
      return true;
    });
    Variant(from, out / "near-snapshot-short-q.bag", [&](record::BagMessage& m, json& j) {
      if (m.topic == scenes && j["seq"] == 1) j["snapshot"]["q_rad"].erase(0);
      return true;
    });
    Variant(from, out / "near-duplicate-seq.bag", [&](record::BagMessage& m, json& j) {
      if (m.topic == scenes && j["seq"] == 1) j["seq"] = 0;
      return true;
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
