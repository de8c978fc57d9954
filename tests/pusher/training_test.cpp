#include "engine/pusher/training.h"

#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/pusher/learned_pusher.h"
#include "engine/pusher/push_env.h"
#include "engine/pusher/push_oracle.h"
#include "engine/rl/ppo.h"
#include "engine/rl/trainer.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::pusher {
namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) {
  const fs::path d = testing_support::ProcessTempDir("pushtamp_training_test_") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path Config(const fs::path& dir) {
  const fs::path data = testing::WriteDataset(dir / "d.jsonl", {testing::Interlock2x2(), testing::Interlock2x2(0.5)});
  const fs::path c = dir / "config.json";
  std::ofstream(c) << testing::TinyTrainConfig({data.string()}).dump(2);
  return c;
}

std::vector<float> Weights(const fs::path& policy) {
  std::vector<float> all;
  for (const rl::NamedTensor& t : rl::LoadExportedWeights(policy)) all.insert(all.end(), t.values.begin(), t.values.end());
  return all;
}

TEST(TrainPusher, ShortRunWritesMetricsCurvesCheckpointAndPolicy) {
  const fs::path dir = Dir("short");
  TrainingOptions o;
  o.config = Config(dir);
  o.out_dir = dir / "out";
  o.progress = false;
  const nlohmann::json r = TrainPusher(o);
  EXPECT_EQ(r["steps_trained"], 20);
  EXPECT_EQ(r["updates"], 2);
  EXPECT_TRUE(r["finished"].get<bool>());
  // no push transit was cut by the wall-clock safety cap: every -2 was the check budget's
  EXPECT_EQ(r["wall_capped_transits"], 0);
  for (const char* f : {"metrics.csv", "curves.png", "checkpoint.pt", "policy.pt"}) {
    EXPECT_TRUE(fs::exists(o.out_dir / f)) << f;
    EXPECT_GT(fs::file_size(o.out_dir / f), 100u) << f;
  }
  std::ifstream csv(o.out_dir / "metrics.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 2);
}

// several runs in one plot (make_pusher_model's seeds.png): written for up to six, refused beyond,
// and a missing metrics file is named
TEST(TrainPusher, SeveralRunsCurvesGoInOnePlot) {
  const fs::path dir = Dir("runs");
  const fs::path metrics = dir / "metrics.csv";
  std::ofstream(metrics) << "update,global_step,episodes,window_episodes,mean_return,mean_length,success_rate\n"
                         << "1,100,10,10,-1.0,5.0,0.5\n2,200,20,20,4.0,3.0,0.8\n";
  const fs::path png = dir / "seeds.png";
  PlotPusherRuns({{"seed-1", metrics}, {"seed-2", metrics}}, png, -2.0, 10.0, "two seeds");
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_THROW(PlotPusherRuns(std::vector<LabelledMetrics>(7, {"s", metrics}), dir / "seven.png", -2.0, 10.0, "t"), Error);
  const std::string missing = testing_support::ErrorOf(
      [&] { PlotPusherRuns({{"seed-1", metrics}, {"seed-2", dir / "none.csv"}}, dir / "x.png", -2.0, 10.0, "t"); });
  EXPECT_NE(missing.find("none.csv"), std::string::npos) << missing;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(TrainPusher, SnapshotsAreTakenAtEveryMultipleOfTheirInterval) {
  // 2 updates of 10 steps; a snapshot every 10 steps: one after each update, the last = policy.pt
  const fs::path dir = Dir("snapshots");
  TrainingOptions o;
  o.config = Config(dir);
  o.out_dir = dir / "out";
  o.progress = false;
  o.snapshot_every_steps = 10;
  TrainPusher(o);
  EXPECT_TRUE(fs::exists(o.out_dir / "snapshots" / "policy-10.pt"));
  ASSERT_TRUE(fs::exists(o.out_dir / "snapshots" / "policy-20.pt"));
  EXPECT_EQ(Weights(o.out_dir / "snapshots" / "policy-20.pt"), Weights(o.out_dir / "policy.pt"));
  EXPECT_NE(Weights(o.out_dir / "snapshots" / "policy-10.pt"), Weights(o.out_dir / "policy.pt"));
  // an interval longer than the run: none
  TrainingOptions none = o;
  none.out_dir = dir / "none";
  none.snapshot_every_steps = 1000;
  TrainPusher(none);
  EXPECT_FALSE(fs::exists(none.out_dir / "snapshots"));
}

TEST(TrainPusher, ExportedPolicyActsAsTheNetInTraining) {
  const fs::path dir = Dir("export");
  RegisterPushEnv();
  rl::Trainer trainer(rl::LoadTrainConfig(Config(dir).string()));
  trainer.initialize();
  trainer.step();
  trainer.export_policy(dir / "policy.pt");
  // with the tiny net the image is 100 x 100 and the actions the grid's: it loads as a pusher
  LearnedPusher pusher((dir / "policy.pt").string(), PusherGeometry::Default(), false);
  cv::Mat objects(100, 100, CV_8U, cv::Scalar(0));
  objects(cv::Rect(40, 40, 25, 18)).setTo(1);
  std::vector<float> in(10000);
  ObjectsToFloats(objects, in.data());
  EXPECT_EQ(pusher.policy().probabilities(in.data(), nullptr), trainer.policy().probabilities(in.data(), nullptr));
  std::mt19937_64 a(3), b(3);
  int greedy[4];
  trainer.policy().act(in.data(), nullptr, 1, a, true, greedy, nullptr, nullptr);
  EXPECT_EQ(pusher.Choose(objects, b), (push::PushAction{greedy[0], greedy[1], greedy[2], greedy[3]}));
}

TEST(TrainPusher, ResumeAfterAStopReproducesTheUninterruptedRun) {
  const fs::path dir = Dir("resume");
  const fs::path config = Config(dir);
  TrainingOptions whole;
  whole.config = config;
  whole.out_dir = dir / "whole";
  whole.progress = false;
  TrainPusher(whole);

  TrainingOptions cut = whole;
  cut.out_dir = dir / "cut";
  cut.stop_after_updates = 1;
  const nlohmann::json first = TrainPusher(cut);
  EXPECT_EQ(first["updates"], 1);
  EXPECT_FALSE(first["finished"].get<bool>());
  cut.stop_after_updates.reset();
  cut.resume = true;
  const nlohmann::json second = TrainPusher(cut);
  EXPECT_EQ(second["resumed_from_step"], 10);
  EXPECT_EQ(second["updates"], 2);
  EXPECT_EQ(Weights(whole.out_dir / "policy.pt"), Weights(cut.out_dir / "policy.pt"));
  // the resumed metrics hold each update once
  std::ifstream csv(cut.out_dir / "metrics.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 2);
}

TEST(TrainPusher, ConfigForAnotherEnvIsRefused) {
  const fs::path dir = Dir("other");
  TrainingOptions o;
  o.config = dir / "c.json";
  std::ofstream(o.config) << R"({"env": {"name": "cartpole"}})";
  o.out_dir = dir / "out";
  o.progress = false;
  EXPECT_THROW(TrainPusher(o), Error);
}

}  // namespace
}  // namespace pushtamp::pusher
