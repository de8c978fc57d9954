#include "engine/hybrid/evaluation.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/perception/cube_estimator.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"
#include "engine/sim/authors_scene.h"
#include "tests/support/test_support.h"

namespace pushtamp::hybrid {
namespace {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> CsvCells(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// two 4-cube scenes, the solver alone, a 1e-6 s budget: each run ends at once (TIMEOUT), after the
// planner's first estimate (made in initialize(), before the budget is checked)
EvaluateOptions QuickDepthRun(const std::string& folder) {
  EvaluateOptions o;
  o.blocks = {4};
  o.scenes = 2;
  o.methods = {"solver"};
  o.budget_s = 1e-6;
  o.settle_s = 0.0;
  o.progress = false;
  o.observe = "depth";
  o.out_dir = testing_support::TestTempDir() / folder;
  fs::remove_all(o.out_dir);
  return o;
}

// a depth run's results.csv has each run's largest pose errors before the seconds; they are read
// back from the shards on a resume and written again as they were
TEST(Evaluate, ADepthRunsPoseErrorsRoundTripThroughAResume) {
  const EvaluateOptions o = QuickDepthRun("evaluate_depth_columns");
  const nlohmann::json first = Evaluate(o);
  const auto rows = CsvCells(o.out_dir / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  ASSERT_EQ(rows[0].size(), 13u);
  EXPECT_EQ(rows[0][9], "max_pose_error_m");
  EXPECT_EQ(rows[0][10], "max_rotation_error_rad");
  EXPECT_EQ(rows[0][11], "perception");
  EXPECT_EQ(rows[0][12], "seconds");
  double worst_m = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 13u);
    EXPECT_EQ(rows[i][11], "");  // no perception failure
    const double m = std::stod(rows[i][9]), rad = std::stod(rows[i][10]);
    EXPECT_GT(m, 0.0);        // the estimate is measurably off ...
    EXPECT_LT(m, 0.005);      // ... by millimetres
    EXPECT_LT(rad, 0.1);
    worst_m = std::max(worst_m, m);
  }
  EXPECT_NEAR(first["max_pose_error_m"].get<double>(), worst_m, 1e-6);
  EXPECT_EQ(first["observe"], "depth");
  // the resume runs nothing and writes the same table from the shards
  std::ifstream before_in(o.out_dir / "results.csv");
  const std::string before((std::istreambuf_iterator<char>(before_in)), {});
  fs::remove(o.out_dir / "results.csv");
  const nlohmann::json resumed = Evaluate(o);
  EXPECT_EQ(resumed["runs_before_resume"], 2);
  std::ifstream after_in(o.out_dir / "results.csv");
  const std::string after((std::istreambuf_iterator<char>(after_in)), {});
  EXPECT_EQ(after, before);
  EXPECT_EQ(resumed["max_pose_error_m"], first["max_pose_error_m"]);
  // the folder says how much more clear the solver kept; a depth folder from before that (planned
  // at the truth's clearances) is not resumed into
  nlohmann::json options = nlohmann::json::parse(std::ifstream(o.out_dir / "options.json"));
  EXPECT_EQ(options["planning_clearance_m"], perception::DefaultCubeEstimatorConfig().planning_clearance_m);
  options.erase("planning_clearance_m");
  std::ofstream(o.out_dir / "options.json") << options.dump(2) << "\n";
  const std::string error = testing_support::ErrorOf([&] { Evaluate(o); });
  EXPECT_NE(error.find("another planning_clearance_m"), std::string::npos) << error;
  // nor one planned on the estimator before it looked for cubes on cubes
  options["planning_clearance_m"] = perception::DefaultCubeEstimatorConfig().planning_clearance_m;
  ASSERT_EQ(options["observe_max_levels"], perception::DefaultCubeEstimatorConfig().max_levels);
  options.erase("observe_max_levels");
  std::ofstream(o.out_dir / "options.json") << options.dump(2) << "\n";
  const std::string levels_error = testing_support::ErrorOf([&] { Evaluate(o); });
  EXPECT_NE(levels_error.find("another observe_max_levels"), std::string::npos) << levels_error;
}

// a folder's rows belong to one --observe: a resume with the other is refused naming options.json
TEST(Evaluate, AResumeWithAnotherObserveIsRefusedNamingOptionsJson) {
  EvaluateOptions o = QuickDepthRun("evaluate_observe_refused");
  o.observe = "truth";
  Evaluate(o);
  // a truth run's table is as before --observe: ten columns, seconds last
  const auto rows = CsvCells(o.out_dir / "results.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].size(), 10u);
  o.observe = "depth";
  const std::string error = testing_support::ErrorOf([&] { Evaluate(o); });
  EXPECT_NE(error.find("options.json"), std::string::npos) << error;
  EXPECT_NE(error.find("another observe (\"truth\", now \"depth\")"), std::string::npos) << error;
}

// a folder written before --observe (options.json without it, ten-column rows) resumes as the
// truth run it was, and refuses a depth resume
TEST(Evaluate, AFolderFromBeforeObserveResumesAsATruthRun) {
  EvaluateOptions o = QuickDepthRun("evaluate_before_observe");
  o.observe = "truth";
  Evaluate(o);
  nlohmann::json options = nlohmann::json::parse(std::ifstream(o.out_dir / "options.json"));
  ASSERT_TRUE(options.contains("observe"));
  options.erase("observe");
  std::ofstream(o.out_dir / "options.json") << options.dump(2) << "\n";
  fs::remove(o.out_dir / "results.csv");
  const nlohmann::json resumed = Evaluate(o);
  EXPECT_EQ(resumed["runs_before_resume"], 2);
  o.observe = "depth";
  const std::string error = testing_support::ErrorOf([&] { Evaluate(o); });
  EXPECT_NE(error.find("options.json"), std::string::npos) << error;
  EXPECT_NE(error.find("another observe"), std::string::npos) << error;
}

// the authors' fig. 9 as they judged it: their scenes, their solver's settings, success = a plan
// found. the rows say SOLVED with no cube on the plate (nothing ran), the summary says what
// success meant, and options.json keeps the solver's settings: a resume with others is refused
TEST(Evaluate, TheAuthorsCriterionRunsTheirScenesAndSettingsWithoutExecuting) {
  EvaluateOptions o = QuickDepthRun("evaluate_authors_plan_only");
  o.observe = "truth";
  o.budget_s = 20.0;
  o.generator = "authors";
  o.execution = "none";
  o.tamp_config = AssetPath("config/tamp-authors.json");
  const nlohmann::json r = Evaluate(o);
  EXPECT_EQ(r["success_means"], "a plan found (not executed)");
  EXPECT_EQ(r["tamp_config"], "tamp-authors.json");
  const auto rows = CsvCells(o.out_dir / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  int solved = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    if (rows[i][7] != "SOLVED") continue;
    ++solved;
    EXPECT_EQ(rows[i][3], "1");
    EXPECT_EQ(rows[i][6], "0");  // blocks on the plate: nothing was executed
  }
  EXPECT_GT(solved, 0);
  const nlohmann::json options = nlohmann::json::parse(std::ifstream(o.out_dir / "options.json"));
  EXPECT_EQ(options["tamp_settings"]["finger_clearance_m"], -0.01);
  EXPECT_EQ(options["execution"], "none");
  o.tamp_config.clear();
  const std::string error = testing_support::ErrorOf([&] { Evaluate(o); });
  EXPECT_NE(error.find("options.json"), std::string::npos) << error;
}

// --save-scenes: each scene as its runs got it, which loads back as the same cubes
TEST(Evaluate, SavedScenesAreTheScenesTheRunsGot) {
  EvaluateOptions o = QuickDepthRun("evaluate_save_scenes");
  o.observe = "truth";
  o.generator = "authors";
  o.save_scenes = true;
  Evaluate(o);
  for (int i = 0; i < 2; ++i) {
    const uint64_t seed = SceneSeed(o.seed, 4, i);
    const fs::path file = o.out_dir / "scenes" / ("4-" + std::to_string(seed) + ".json");
    ASSERT_TRUE(fs::exists(file)) << file;
    const scene::Scene saved = scene::LoadScene(file);
    const scene::Scene made = sim::GenerateAuthors(4, seed, scene::DefaultGeneratorConfig());
    ASSERT_EQ(saved.blocks.size(), made.blocks.size());
    for (size_t b = 0; b < made.blocks.size(); ++b) EXPECT_LT((saved.blocks[b].p_WB - made.blocks[b].p_WB).norm(), 1e-6) << b;
  }
}

TEST(Evaluate, AnUnknownObserveIsRefused) {
  EvaluateOptions o = QuickDepthRun("evaluate_observe_unknown");
  o.observe = "sonar";
  const std::string error = testing_support::ErrorOf([&] { Evaluate(o); });
  EXPECT_NE(error.find("--observe 'sonar'"), std::string::npos) << error;
}


// every execution failure becomes its own status in results.csv and survives a resume's read of
// the shards; a planner failure with a clean execution, or none, stays FAILED; perception first
TEST(Evaluate, EveryExecutionFailureIsItsOwnStatusInTheRows) {
  const fs::path dir = testing_support::TestTempDir() / "statuses";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream shard(dir / "worker_0.csv");
  std::vector<std::string> expected;
  uint64_t seed = 0;
  for (const execute::Failure kind : execute::AllFailures()) {
    tamp::ExecutionResult e;
    e.failures.push_back({kind, "what happened", 1.0});
    EvaluateRow r;
    r.seed = seed++;
    r.cubes = 5;
    r.method = "heuristic";
    r.status = internal::RunStatus(StepStatus::FAILED, false, &e);
    EXPECT_EQ(r.status, execute::ToString(kind));
    expected.push_back(r.status);
    shard << internal::RowLine(r, false) << '\n';
  }
  shard.close();
  const auto rows = internal::ReadShards(dir, false);
  ASSERT_EQ(rows.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(rows.at("5," + std::to_string(i) + ",heuristic").status, expected[i]);
  }
  // the names are distinct, so a table can count each
  std::vector<std::string> sorted = expected;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());

  tamp::ExecutionResult clean;
  clean.blocks_on_plate = 0;  // no cubes: every cube on the plate, no failure
  EXPECT_EQ(internal::RunStatus(StepStatus::FAILED, false, &clean), "FAILED");
  EXPECT_EQ(internal::RunStatus(StepStatus::FAILED, false, nullptr), "FAILED");
  EXPECT_EQ(internal::RunStatus(StepStatus::SOLVED, false, &clean), "SOLVED");
  tamp::ExecutionResult slipped;
  slipped.failures.push_back({execute::Failure::kSlip, "x", 0.0});
  EXPECT_EQ(internal::RunStatus(StepStatus::TIMEOUT, false, &slipped), "TIMEOUT");  // the budget decided
  EXPECT_EQ(internal::RunStatus(StepStatus::FAILED, true, &slipped), "PERCEPTION_FAILED");
}

}  // namespace
}  // namespace pushtamp::hybrid
