#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = 0;
  std::string out;  // stdout and stderr together
};

CliRun Cli(const std::string& args) {
  const auto run = pushtamp::testing_support::RunShell(std::string(PUSHTAMP_CLI) + " " + args);
  return {run.exit_code(), run.output};
}

fs::path Temp(const std::string& name) { return ::pushtamp::testing_support::TestTempDir() / ("pushtamp_cli_" + name); }

TEST(Cli, HelpListsTheSubcommands) {
  const CliRun r = Cli("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* sub : {"scene", "fk", "ik", "demo", "push"}) EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  EXPECT_NE(Cli("").code, 0);
}

TEST(Cli, GenerateThenShowAsJson) {
  const fs::path p = Temp("s.json");
  const CliRun gen = Cli("scene --generate interlock --blocks 5 --seed 3 --out " + p.string());
  ASSERT_EQ(gen.code, 0) << gen.out;
  ASSERT_TRUE(fs::exists(p));
  const CliRun show = Cli("scene --show " + p.string() + " --json");
  ASSERT_EQ(show.code, 0) << show.out;
  const nlohmann::json j = nlohmann::json::parse(show.out);
  EXPECT_EQ(j["blocks"].size(), 5u);
  EXPECT_EQ(j["provenance"]["generator"], "interlock");
  EXPECT_EQ(j["provenance"]["seed"], 3);
  fs::remove(p);
}

TEST(Cli, MalformedSceneExitsNonZeroNamingTheField) {
  const fs::path p = Temp("bad.json");
  ASSERT_EQ(Cli("scene --generate uniform --blocks 4 --seed 1 --out " + p.string()).code, 0);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(p));
  j["blocks"][3]["friction"] = "sticky";
  std::ofstream(p) << j.dump(2);
  const CliRun r = Cli("scene --show " + p.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("blocks[3].friction"), std::string::npos) << r.out;
  EXPECT_EQ(Cli("scene --show /nonexistent.json").code, 1);
  fs::remove(p);
}

TEST(Cli, FkReportsTheReadyFlange) {
  const CliRun r = Cli("fk --q 0,-0.785398163,0,-2.35619449,0,1.570796327,0.785398163 --link panda_link8 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["pose"]["p_m"][0].get<double>(), 0.3069, 1e-4);
  EXPECT_NEAR(j["pose"]["p_m"][2].get<double>(), 0.5903, 1e-4);
  EXPECT_NE(Cli("fk --q 1,2,3").code, 0);
}

TEST(Cli, IkSolvesAndFailsWithExitCodes) {
  const CliRun ok = Cli("ik --pose 0.5,0.05,0.1,3.14159265,0,0.3 --json");
  ASSERT_EQ(ok.code, 0) << ok.out;
  const nlohmann::json j = nlohmann::json::parse(ok.out);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_LT(j["position_error_m"].get<double>(), 1e-3);
  EXPECT_EQ(Cli("ik --pose 2.5,0,0.1,3.14159265,0,0 --json").code, 1);
}

TEST(Cli, PushPrintsFlagsAndWritesTheSceneAfter) {
  const fs::path s = Temp("push_s.json"), after = Temp("push_after.json"), images = Temp("push_images");
  ASSERT_EQ(Cli("scene --generate interlock --blocks 4 --seed 3 --out " + s.string()).code, 0);
  const CliRun r = Cli("push " + s.string() + " 10 2 10 19 --json --out " + after.string() + " --images " + images.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["valid_i"].get<bool>());
  EXPECT_TRUE(j["valid_e"].get<bool>());
  EXPECT_TRUE(j["valid_c"].get<bool>());
  EXPECT_TRUE(fs::exists(after));
  for (const char* f : {"objects_before.png", "objects_after.png", "bin_before.png", "bin_after.png", "push.png"}) {
    EXPECT_TRUE(fs::exists(images / f)) << f;
  }
  fs::remove(s);
  fs::remove(after);
  fs::remove_all(images);
}

TEST(Cli, PushWithBadIndicesOrSceneWritesNothing) {
  const fs::path s = Temp("push_bad_s.json"), after = Temp("push_bad_after.json");
  ASSERT_EQ(Cli("scene --generate interlock --blocks 4 --seed 3 --out " + s.string()).code, 0);
  const CliRun r = Cli("push " + s.string() + " 10 2 10 31 --out " + after.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("ey = 31 is outside the grid [0, 30]"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(after));
  std::ofstream(s) << "{\"schema_version\": 1}";
  const CliRun bad = Cli("push " + s.string() + " 1 1 2 2 --out " + after.string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("field 'bin': missing"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(after));
  fs::remove(s);
}

TEST(Cli, SolveSolvesASpreadSceneAndRejectsAnInterlock) {
  const fs::path spread = Temp("solve_u4.json"), lock = Temp("solve_i4.json"), plan = Temp("solve_plan.json");
  ASSERT_EQ(Cli("scene --generate uniform --blocks 4 --seed 0 --out " + spread.string()).code, 0);
  ASSERT_EQ(Cli("scene --generate interlock --blocks 4 --seed 3 --out " + lock.string()).code, 0);
  const CliRun ok = Cli("solve " + spread.string() + " --json --plan-out " + plan.string());
  ASSERT_EQ(ok.code, 0) << ok.out;
  const nlohmann::json j = nlohmann::json::parse(ok.out);
  EXPECT_TRUE(j["solved"].get<bool>());
  EXPECT_EQ(j["status"], "SOLVED");
  EXPECT_EQ(j["pddl_plan"].size(), 8u);  // a pick and a place per block
  EXPECT_TRUE(fs::exists(plan));
  const CliRun no = Cli("solve " + lock.string() + " --json");
  EXPECT_EQ(no.code, 1) << no.out;
  EXPECT_EQ(nlohmann::json::parse(no.out)["status"], "FAILED");
  EXPECT_NE(Cli("solve " + Temp("missing.json").string()).code, 0);
  for (const auto& f : {spread, lock, plan}) fs::remove(f);
}

TEST(Cli, DatasetKeepsOnlyUnsolvableScenes) {
  const fs::path out = Temp("dataset.jsonl");
  const CliRun r = Cli("dataset --blocks 8 --count 6 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(out);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_TRUE(j.contains("seed")) << line;
    // every scene kept is one the solver cannot solve when asked again on its own
    const fs::path scene = Temp("dataset_scene.json");
    std::ofstream(scene) << j["scene"].dump();
    const CliRun again = Cli("solve " + scene.string() + " --json");
    EXPECT_EQ(again.code, 1) << again.out;
    EXPECT_FALSE(nlohmann::json::parse(again.out)["solved"].get<bool>());
    fs::remove(scene);
    ++lines;
  }
  // eight random blocks in the centre region jam often: some of six seeds must be kept
  EXPECT_GE(lines, 1);
  EXPECT_LE(lines, 6);
  fs::remove(out);
}

TEST(Cli, DemoRunsOnTheDefaultScene) {
  const CliRun r = Cli("demo --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["settle"]["settled"].get<bool>());
  EXPECT_EQ(j["initial_penetrations_over_1mm"], 0);
  EXPECT_LT(j["max_block_move_m"].get<double>(), 1e-3);
  // the default scene is an interlock: no pick order works until something is pushed
  EXPECT_EQ(j["solver"]["status"], "FAILED");
  EXPECT_TRUE(j["solver"]["plan"].empty());
}

}  // namespace
