#include "engine/pusher/scene_dataset.h"

#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::pusher {
namespace {

namespace fs = std::filesystem;

fs::path SceneDatasetDir() { return testing_support::ProcessTempDir("pushtamp_dataset_test_"); }

TEST(SceneDataset, ReadsEveryLineWithItsSeedAndScene) {
  const fs::path p = testing::WriteDataset(SceneDatasetDir() / "two.jsonl", {testing::Interlock2x2(), testing::OneBlock(0.5, 0.0)});
  const std::vector<DatasetScene> d = LoadSceneDataset(p);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].seed, 0u);
  EXPECT_EQ(d[1].seed, 1u);
  EXPECT_EQ(d[0].scene.blocks.size(), 4u);
  EXPECT_EQ(d[1].scene.blocks.size(), 1u);
  EXPECT_EQ(d[1].source, p.string() + ":2");
}

TEST(SceneDataset, MalformedLineNamesFileAndLine) {
  const fs::path p = SceneDatasetDir() / "bad.jsonl";
  testing::WriteDataset(p, {testing::Interlock2x2()});
  { std::ofstream(p, std::ios::app) << "{\"seed\": 4, \"scene\": \n"; }
  try {
    LoadSceneDataset(p);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ":2"), std::string::npos) << e.what();
  }
}

TEST(SceneDataset, LineWithoutSceneOrWithBadSceneIsAnError) {
  const fs::path p = SceneDatasetDir() / "noscene.jsonl";
  { std::ofstream(p) << "{\"seed\": 1}\n"; }
  EXPECT_THROW(LoadSceneDataset(p), Error);
  const fs::path q = SceneDatasetDir() / "badscene.jsonl";
  { std::ofstream(q) << "{\"seed\": 1, \"scene\": {\"schema_version\": 1}}\n"; }
  try {
    LoadSceneDataset(q);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(q.string() + ":1"), std::string::npos) << e.what();
  }
}

TEST(SceneDataset, MissingFileNamesIt) {
  try {
    LoadSceneDataset("/nonexistent/dir/scenes.jsonl");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scenes.jsonl"), std::string::npos);
  }
}

TEST(SceneDataset, SameSeedInTwoFilesIsRefused) {
  const fs::path a = testing::WriteDataset(SceneDatasetDir() / "a.jsonl", {testing::Interlock2x2()});
  const fs::path b = testing::WriteDataset(SceneDatasetDir() / "b.jsonl", {testing::Interlock2x2(0.3)});
  EXPECT_THROW(LoadSceneDatasets({a.string(), b.string()}), Error);
  const fs::path c = testing::WriteDataset(SceneDatasetDir() / "c.jsonl", {testing::Interlock2x2(0.3)}, "other");
  EXPECT_EQ(LoadSceneDatasets({a.string(), c.string()}).size(), 2u);
}

}  // namespace
}  // namespace pushtamp::pusher
