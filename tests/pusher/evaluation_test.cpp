#include "engine/pusher/evaluation.h"

#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/scene/scene_generators.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::pusher {
namespace {

EvaluationOptions Small(int jobs) {
  EvaluationOptions o;
  o.pusher.kind = "random";
  o.scenes = 3;
  o.max_pushes = 3;
  o.seed = 5000;
  o.jobs = jobs;
  o.progress = false;
  return o;
}

TEST(EvaluatePusher, ResultsDoNotDependOnTheNumberOfWorkers) {
  std::vector<EpisodeRecord> one, two;
  const nlohmann::json a = EvaluatePusher(Small(1), &one);
  const nlohmann::json b = EvaluatePusher(Small(2), &two);
  ASSERT_EQ(one.size(), 3u);
  ASSERT_EQ(two.size(), 3u);
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].seed, two[i].seed);
    EXPECT_EQ(one[i].made_solvable, two[i].made_solvable);
    EXPECT_EQ(one[i].pushes, two[i].pushes);
    EXPECT_EQ(one[i].invalid_pushes, two[i].invalid_pushes);
  }
  EXPECT_EQ(a["made_solvable"], b["made_solvable"]);
  EXPECT_EQ(a["scenes"], 3);
}

TEST(EvaluatePusher, WritesEpisodesAndSummaryThatAgree) {
  EvaluationOptions o = Small(2);
  o.out_dir = testing_support::ProcessTempDir("pushtamp_eval_test_") / "out";
  std::vector<EpisodeRecord> records;
  const nlohmann::json r = EvaluatePusher(o, &records);
  std::ifstream csv(o.out_dir / "episodes.csv");
  std::string line;
  int rows = 0, made = 0;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    ++rows;
    made += line.find(",1,") != std::string::npos && line.find(",1,") == line.find(',') ? 1 : 0;
  }
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(made, r["made_solvable"].get<int>());
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(o.out_dir / "summary.json"));
  EXPECT_EQ(summary["made_solvable"], r["made_solvable"]);
  EXPECT_EQ(summary["scenes"], 3);
  // no push transit was cut by the wall-clock safety cap: every Valid_i was the check budget's
  EXPECT_EQ(r["wall_capped_transits"], 0);
}

// a seed whose scene the generator cannot make is skipped and named, and the next seed runs in its
// place (the seeds' validation once died on 8-cube cluster seed 2000016)
TEST(EvaluatePusher, ASeedTheGeneratorCannotMakeIsSkippedAndNamed) {
  EvaluationOptions o = Small(1);
  o.generator = "cluster";
  o.blocks = 8;
  o.scenes = 1;
  o.max_pushes = 1;
  o.seed = 2000016;
  EXPECT_THROW(scene::GenerateCluster(8, 2000016, scene::DefaultGeneratorConfig()), Error);
  std::vector<EpisodeRecord> records;
  const nlohmann::json r = EvaluatePusher(o, &records);
  EXPECT_EQ(r["unplaceable_seeds"], nlohmann::json::array({2000016}));
  ASSERT_EQ(records.size(), 1u);
  EXPECT_GT(records[0].seed, 2000016u);
}

TEST(EvaluatePusher, BadOptionsAreErrors) {
  EvaluationOptions o = Small(1);
  o.scenes = 0;
  EXPECT_THROW(EvaluatePusher(o), Error);
  o = Small(1);
  o.pusher.kind = "learned";
  o.pusher.policy = "/nonexistent/policy.pt";
  EXPECT_THROW(EvaluatePusher(o), Error);
}

}  // namespace
}  // namespace pushtamp::pusher
