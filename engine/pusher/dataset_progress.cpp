#include "engine/pusher/dataset_progress.h"

#include <limits>
#include <string>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::pusher {

namespace {

// a count in 0 .. int's range (checked before the cast)
int Count(const JsonReader& r, const std::string& key) {
  const long long v = r.Integer(key);
  if (v < 0 || v > std::numeric_limits<int>::max()) throw FieldError(r.source(), key, "expected a count >= 0");
  return static_cast<int>(v);
}

}  // namespace

void SaveDatasetProgress(const std::filesystem::path& path, const nlohmann::json& arguments, const DatasetProgress& p) {
  const nlohmann::json j = {{"arguments", arguments}, {"next", p.next},         {"bytes", p.bytes},
                            {"unsolvable", p.unsolvable}, {"solved", p.solved}, {"timeouts", p.timeouts},
                            {"solver_s", p.solver_s}};
  WriteTextFileAtomic(path, j.dump(2) + "\n");
}

DatasetProgress LoadDatasetProgress(const std::filesystem::path& path, const nlohmann::json& arguments) {
  const nlohmann::json j = ParseJsonFile(path.string());
  const JsonReader r(j, "", path.string());
  if (r.Get("arguments") != arguments) {
    throw FileError(path.string(), "an interrupted dataset run with other arguments (" + r.Get("arguments").dump() +
                                       "); rerun it with those, or delete this file and its .partial to start over");
  }
  DatasetProgress p;
  p.next = Count(r, "next");
  const long long bytes = r.Integer("bytes");
  if (bytes < 0) throw FieldError(path.string(), "bytes", "expected a size >= 0");
  p.bytes = static_cast<std::uintmax_t>(bytes);
  p.unsolvable = Count(r, "unsolvable");
  p.solved = Count(r, "solved");
  p.timeouts = Count(r, "timeouts");
  p.solver_s = r.NonNegative("solver_s");
  if (static_cast<long long>(p.solved) + p.unsolvable != p.next) {
    throw FieldError(path.string(), "next", std::to_string(p.next) + " scenes done, but " + std::to_string(p.solved) +
                                                " solved and " + std::to_string(p.unsolvable) + " unsolvable");
  }
  if (p.timeouts > p.unsolvable) throw FieldError(path.string(), "timeouts", "more timeouts than unsolvable scenes");
  return p;
}

}  // namespace pushtamp::pusher
