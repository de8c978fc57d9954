#pragma once

// the progress file of `pushtamp dataset` (OUT.progress beside OUT.partial): where an interrupted
// run stopped, so a rerun with the same arguments resumes there (docs/RELIABILITY.md)
#include <cstdint>
#include <filesystem>

#include <nlohmann/json.hpp>

namespace pushtamp::pusher {

// the scenes done, the counters and the length of the partial file that holds their lines
struct DatasetProgress {
  int next = 0;  // scenes done: every scene was solved or not, so solved + unsolvable == next
  std::uintmax_t bytes = 0;
  int unsolvable = 0, solved = 0, timeouts = 0;  // timeouts <= unsolvable
  double solver_s = 0;
};

// written atomically (after each scene, so a kill loses at most the scene in flight); `arguments`
// are those that decide the dataset's content
void SaveDatasetProgress(const std::filesystem::path& path, const nlohmann::json& arguments, const DatasetProgress& p);

// throws pushtamp::Error naming the file (and the field) for a missing or malformed file, counts
// that contradict each other, or a run with other arguments than `arguments`
DatasetProgress LoadDatasetProgress(const std::filesystem::path& path, const nlohmann::json& arguments);

}  // namespace pushtamp::pusher
