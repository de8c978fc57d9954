// the files of `pushtamp dataset`: the first byte picks the reader, the rest is the file.
//   even: OUT.progress (pusher::LoadDatasetProgress), against a fixed run's arguments and against
//         the arguments the file itself holds (to get past the comparison); what loads must save
//         and load back the same
//   odd:  the dataset's json lines (pusher::LoadSceneDatasets over the one file, as the push env
//         reads them)
// a rejection must name the file.
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/pusher/dataset_progress.h"
#include "engine/pusher/scene_dataset.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using namespace pushtamp;

void Named(const std::string& path, const std::function<void()>& load) { fuzz::LoadNamed(path, load); }

void Progress(const std::string& path, const std::string& text) {
  // the arguments of `pushtamp dataset --out x` with the defaults (tamp.json: 20 s)
  static const nlohmann::json fixed = {{"blocks", 5},           {"count", 200},      {"generator", "uniform"},
                                       {"first_seed", 0},        {"time_limit_s", 20.0}, {"keep_solvable", false},
                                       {"region", ""}};
  Named(path, [&] { pusher::LoadDatasetProgress(path, fixed); });
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("arguments")) return;
  const nlohmann::json own = j["arguments"];
  Named(path, [&] {
    const pusher::DatasetProgress p = pusher::LoadDatasetProgress(path, own);
    const std::string again = path + ".again";
    pusher::SaveDatasetProgress(again, own, p);
    const pusher::DatasetProgress q = pusher::LoadDatasetProgress(again, own);
    if (q.next != p.next || q.bytes != p.bytes || q.unsolvable != p.unsolvable || q.solved != p.solved ||
        q.timeouts != p.timeouts || q.solver_s != p.solver_s) {
      std::fprintf(stderr, "fuzz: a saved progress file loads back different\n");
      std::abort();
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text = fuzz::Text(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    Progress(fuzz::WriteInput(text, ".progress").string(), text);
  } else {
    const std::string path = fuzz::WriteInput(text, ".jsonl").string();
    Named(path, [&] { pusher::LoadSceneDatasets({path}); });
  }
  return 0;
}
