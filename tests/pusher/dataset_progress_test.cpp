#include "engine/pusher/dataset_progress.h"

#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::pusher {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path Dir() { return testing_support::ProcessTempDir("pushtamp_dataset_progress_test_"); }

const json kArguments = {{"blocks", 3}, {"count", 10}, {"generator", "uniform"}, {"first_seed", 7},
                         {"time_limit_s", 5.0}, {"keep_solvable", false}, {"region", ""}};

using testing_support::ErrorOf;

TEST(DatasetProgress, SavedProgressLoadsBack) {
  const fs::path p = Dir() / "a.progress";
  DatasetProgress saved;
  saved.next = 7;
  saved.bytes = 12345;
  saved.unsolvable = 4;
  saved.solved = 3;
  saved.timeouts = 1;
  saved.solver_s = 12.25;
  SaveDatasetProgress(p, kArguments, saved);
  const DatasetProgress back = LoadDatasetProgress(p, kArguments);
  EXPECT_EQ(back.next, 7);
  EXPECT_EQ(back.bytes, 12345u);
  EXPECT_EQ(back.unsolvable, 4);
  EXPECT_EQ(back.solved, 3);
  EXPECT_EQ(back.timeouts, 1);
  EXPECT_EQ(back.solver_s, 12.25);
}

// a negative count once read as "complete" (a negative start); counts that contradict each other
// and other arguments are refused, each naming the file and the field
TEST(DatasetProgress, BadCountsAndOtherArgumentsNameTheFileAndField) {
  const fs::path p = Dir() / "b.progress";
  auto load = [&](const json& j) {
    std::ofstream(p) << j.dump();
    return ErrorOf([&] { LoadDatasetProgress(p, kArguments); });
  };
  const json good = {{"arguments", kArguments}, {"next", 2},     {"bytes", 100},     {"unsolvable", 1},
                     {"solved", 1},             {"timeouts", 0}, {"solver_s", 1.5}};
  EXPECT_EQ(load(good), "");
  auto with = [&](const std::string& key, const json& value) {
    json j = good;
    j[key] = value;
    return load(j);
  };
  for (const auto& [key, value, what] : std::vector<std::tuple<std::string, json, std::string>>{
           {"next", -1, "field 'next'"},
           {"next", 5000000000LL, "field 'next'"},
           {"next", 3, "3 scenes done, but 1 solved and 1 unsolvable"},
           {"bytes", -1, "field 'bytes'"},
           {"solved", 1.5, "field 'solved'"},
           {"timeouts", 2, "field 'timeouts'"},
           {"solver_s", -1.0, "field 'solver_s'"},
           {"arguments", json{{"blocks", 4}}, "other arguments"}}) {
    const std::string e = with(key, value);
    EXPECT_NE(e.find(p.string()), std::string::npos) << key << ": " << e;
    EXPECT_NE(e.find(what), std::string::npos) << key << ": " << e;
  }
  const std::string missing = ErrorOf([&] { LoadDatasetProgress(Dir() / "none.progress", kArguments); });
  EXPECT_NE(missing.find("none.progress"), std::string::npos) << missing;
}

}  // namespace
}  // namespace pushtamp::pusher
