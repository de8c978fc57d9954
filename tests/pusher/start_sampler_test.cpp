// the start mix: each source and cube count drawn in its configured share, a curriculum's shares
// following the progress, the same draws from the same seed, and bad entries named
#include "engine/pusher/start_sampler.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/pusher/push_env.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::pusher {
namespace {

namespace fs = std::filesystem;

StartSource Dataset(double weight) {
  StartSource s;
  s.datasets = {"d.jsonl"};
  s.weight = weight;
  s.field = "env.starts[0]";
  return s;
}

StartSource Generator(const std::string& name, std::vector<int> blocks, double weight) {
  StartSource s;
  s.generator = name;
  s.blocks = std::move(blocks);
  s.weight = weight;
  s.field = "env.starts[1]";
  return s;
}

// |observed - expected| within 5 standard deviations of a count of n draws
void ExpectShare(int64_t count, int64_t n, double p, const std::string& what) {
  const double observed = static_cast<double>(count) / static_cast<double>(n);
  const double bound = 5 * std::sqrt(p * (1 - p) / static_cast<double>(n));
  EXPECT_NEAR(observed, p, bound) << what << ": " << count << " of " << n;
}

TEST(StartSampler, DrawsEachSourceAndCountInTheConfiguredProportions) {
  // weights 2 : 1 : 0.5 : 0.5 of 4: the dataset 1/2 (each of its 10 scenes 1/20), clusters of 4-8
  // cubes 1/20 each, 8-cube authors' scenes 1/8, dense uniform of 5 and 6 cubes 1/16 each
  const StartSampler sampler({Dataset(2), Generator("cluster", {4, 5, 6, 7, 8}, 1), Generator("authors", {8}, 0.5),
                              Generator("uniform", {5, 6}, 0.5)},
                             {{3, 13}, {0, 0}, {0, 0}, {0, 0}});
  std::mt19937_64 rng(11);
  const int64_t n = 200000;
  std::map<std::pair<int, int>, int64_t> counts;  // (source, blocks or scene)
  std::map<int, int64_t> sources;
  for (int64_t i = 0; i < n; ++i) {
    const StartDraw d = sampler.Draw(rng, 0.3);
    ++sources[d.source];
    if (d.source == 0) {
      ASSERT_GE(d.scene, 3u);
      ASSERT_LT(d.scene, 13u);
      ++counts[{0, static_cast<int>(d.scene)}];
    } else {
      // a "starts" generator's seeds are above every held-out one
      ASSERT_GE(d.seed, kFirstTrainingSeed);
      ++counts[{d.source, d.blocks}];
    }
  }
  ASSERT_EQ(sources.size(), 4u);
  ExpectShare(sources[0], n, 0.5, "dataset");
  ExpectShare(sources[1], n, 0.25, "cluster");
  ExpectShare(sources[2], n, 0.125, "authors");
  ExpectShare(sources[3], n, 0.125, "uniform");
  for (int scene = 3; scene < 13; ++scene) ExpectShare(counts[{0, scene}], n, 0.05, "scene " + std::to_string(scene));
  for (int b = 4; b <= 8; ++b) ExpectShare(counts[{1, b}], n, 0.05, "cluster of " + std::to_string(b));
  ExpectShare(counts[{2, 8}], n, 0.125, "authors of 8");
  ExpectShare(counts[{3, 5}], n, 0.0625, "uniform of 5");
  ExpectShare(counts[{3, 6}], n, 0.0625, "uniform of 6");
  EXPECT_EQ(counts.size(), 10u + 5u + 1u + 2u);  // no other count or scene
}

TEST(StartSampler, ACurriculumsSharesFollowTheProgress) {
  // interlocks fade out, clusters of 8 come in
  StartSource early = Generator("interlock", {5}, 1);
  early.final_weight = 0;
  StartSource late = Generator("cluster", {8}, 0);
  late.final_weight = 3;
  const StartSampler sampler({early, late}, {});
  EXPECT_EQ(sampler.Shares(0), (std::vector<double>{1, 0}));
  EXPECT_EQ(sampler.Shares(1), (std::vector<double>{0, 1}));
  // at 0.25: weights 0.75 and 0.75
  EXPECT_NEAR(sampler.Shares(0.25)[0], 0.5, 1e-12);
  std::mt19937_64 rng(5);
  const int64_t n = 50000;
  int64_t at_start = 0, at_quarter = 0, at_end = 0;
  for (int64_t i = 0; i < n; ++i) {
    at_start += sampler.Draw(rng, 0).source == 0;
    at_quarter += sampler.Draw(rng, 0.25).source == 0;
    at_end += sampler.Draw(rng, 1).source == 0;
  }
  EXPECT_EQ(at_start, n);
  EXPECT_EQ(at_end, 0);
  ExpectShare(at_quarter, n, 0.5, "interlocks at a quarter");
}

TEST(StartSampler, TheSameSeedDrawsTheSameStarts) {
  const StartSampler sampler({Dataset(1), Generator("cluster", {4, 8}, 1)}, {{0, 7}, {0, 0}});
  std::mt19937_64 a(3), b(3), c(4);
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    const StartDraw x = sampler.Draw(a, 0.5), y = sampler.Draw(b, 0.5), z = sampler.Draw(c, 0.5);
    EXPECT_EQ(std::tie(x.source, x.scene, x.blocks, x.seed), std::tie(y.source, y.scene, y.blocks, y.seed));
    differ += std::tie(x.source, x.scene, x.blocks, x.seed) != std::tie(z.source, z.scene, z.blocks, z.seed);
  }
  EXPECT_GT(differ, 100);
}

TEST(StartSampler, StartsConfigIsReadAndItsErrorsNameTheField) {
  const nlohmann::json starts = {{{"dataset", "d/a.jsonl"}, {"weight", 2}},
                                 {{"generator", "cluster"}, {"blocks", {4, 5, 6, 7, 8}}, {"weight", 1}, {"final_weight", 3}},
                                 {{"generator", "uniform"}, {"blocks", 6}, {"region_m", 0.18}, {"weight", 0.5}}};
  const PushEnvConfig c = ParsePushEnvConfig({{"name", "push"}, {"starts", starts}}, "cfg/c.json");
  ASSERT_EQ(c.starts.size(), 3u);
  EXPECT_EQ(c.starts[0].datasets, std::vector<std::string>{"cfg/d/a.jsonl"});
  EXPECT_EQ(c.starts[1].blocks, (std::vector<int>{4, 5, 6, 7, 8}));
  EXPECT_DOUBLE_EQ(c.starts[1].WeightAt(0.5), 2);
  EXPECT_DOUBLE_EQ(c.starts[2].region_m, 0.18);
  EXPECT_FALSE(c.starts[1].legacy_seeds);
  // the older forms load as one source each
  const PushEnvConfig old = ParsePushEnvConfig({{"name", "push"}, {"datasets", {"a.jsonl", "b.jsonl"}}}, "c.json");
  ASSERT_EQ(old.starts.size(), 1u);
  EXPECT_EQ(old.starts[0].datasets.size(), 2u);
  const PushEnvConfig gen = ParsePushEnvConfig({{"name", "push"}, {"generator", "authors"}, {"blocks", 7}}, "c.json");
  ASSERT_EQ(gen.starts.size(), 1u);
  EXPECT_TRUE(gen.starts[0].legacy_seeds);
  EXPECT_EQ(gen.starts[0].blocks, std::vector<int>{7});

  auto error = [](const nlohmann::json& entries) {
    return testing_support::ErrorOf([&] { ParsePushEnvConfig({{"name", "push"}, {"starts", entries}}, "c.json"); });
  };
  auto names = [](const std::string& message, const std::string& field) {
    return message.find("c.json") != std::string::npos && message.find("'" + field + "'") != std::string::npos;
  };
  const nlohmann::json ok = {{"dataset", "a.jsonl"}, {"weight", 1}};
  EXPECT_TRUE(names(error({ok, {{"generator", "spiral"}, {"blocks", 5}, {"weight", 1}}}), "env.starts[1].generator"));
  EXPECT_TRUE(names(error({ok, {{"generator", "cluster"}, {"weight", 1}}}), "env.starts[1].blocks"));
  EXPECT_TRUE(names(error({ok, {{"generator", "cluster"}, {"blocks", {4, 0}}, {"weight", 1}}}), "env.starts[1].blocks[1]"));
  EXPECT_TRUE(names(error({{{"dataset", "a.jsonl"}}}), "env.starts[0].weight"));
  EXPECT_TRUE(names(error({{{"dataset", "a.jsonl"}, {"weight", -1}}}), "env.starts[0].weight"));
  EXPECT_TRUE(names(error({{{"dataset", "a.jsonl"}, {"generator", "cluster"}, {"weight", 1}}}), "env.starts[0]"));
  EXPECT_TRUE(names(error({{{"dataset", "a.jsonl"}, {"blocks", 5}, {"weight", 1}}}), "env.starts[0].blocks"));
  EXPECT_TRUE(names(error({{{"dataset", "a.jsonl"}, {"wieght", 1}}}), "env.starts[0].wieght"));
  EXPECT_TRUE(names(error({ok, {{"generator", "cluster"}, {"blocks", 5}, {"region_m", 0.2}, {"weight", 1}}}),
                    "env.starts[1].region_m"));
  EXPECT_TRUE(names(error(nlohmann::json::array()), "env.starts"));
  // every weight 0 at the end of training
  EXPECT_TRUE(names(error({{{"dataset", "a.jsonl"}, {"weight", 1}, {"final_weight", 0}}}), "env.starts"));
  EXPECT_TRUE(names(testing_support::ErrorOf([] {
                      ParsePushEnvConfig({{"name", "push"}, {"starts", {{{"dataset", "a.jsonl"}, {"weight", 1}}}},
                                          {"datasets", {"a.jsonl"}}},
                                         "c.json");
                    }),
                    "env.starts"));
}

// the env itself draws from a mix: a dataset's scenes and a generator's, the same from the same seed
TEST(StartSampler, ThePushEnvStartsFromEverySourceOfTheMix) {
  const fs::path dir = testing_support::ProcessTempDir("pushtamp_start_mix_test_");
  PushEnvConfig c;
  StartSource data = Dataset(1);
  data.datasets = {testing::WriteDataset(dir / "d.jsonl", {testing::Interlock2x2(), testing::Interlock2x2(0.4)}).string()};
  c.starts = {data, Generator("interlock", {4, 5}, 1)};
  const auto shared = PushEnvShared::Load(c);
  PushEnv a(shared), b(shared);
  std::map<int, int> sources;
  std::set<size_t> counts;
  a.seed(2);
  b.seed(2);
  for (int episode = 0; episode < 8; ++episode) {
    if (episode > 0) {
      a.reset();
      b.reset();
    }
    ASSERT_EQ(a.start_source(), b.start_source());
    EXPECT_EQ(scene::ToJson(a.scene()).dump(), scene::ToJson(b.scene()).dump());
    ++sources[a.start_source()];
    if (a.start_source() == 0) {
      EXPECT_NE(a.start(), nullptr);
    } else {
      EXPECT_GE(static_cast<uint64_t>(a.generated_seed()), kFirstTrainingSeed);
      counts.insert(a.scene().blocks.size());
    }
  }
  EXPECT_GT(sources[0], 0);
  EXPECT_GT(sources[1], 0);
  // a saved state names its source
  PushEnv c2(shared);
  c2.load_state(a.save_state());
  EXPECT_EQ(c2.start_source(), a.start_source());
}

}  // namespace
}  // namespace pushtamp::pusher
