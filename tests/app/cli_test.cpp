#include <array>
#include <map>
#include <sstream>
#include <vector>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_run.h"
#include "tests/support/json_output.h"
#include "tests/support/test_support.h"
#include "tests/support/tiny_pusher_config.h"

namespace {

namespace fs = std::filesystem;

using pushtamp::cli_tests::Cli;
using pushtamp::cli_tests::CliRun;

fs::path Temp(const std::string& name) { return ::pushtamp::testing_support::TestTempDir() / ("pushtamp_cli_" + name); }

TEST(Cli, HelpListsTheSubcommands) {
  const CliRun r = Cli("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* sub : {"scene", "fk", "ik", "demo", "push"}) EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  EXPECT_NE(Cli("").code, 0);
}

TEST(Cli, StartsWithoutLoadingTorchOrTheImageCodecs) {
  // libtorch (~280 libraries) is a plugin loaded by the commands that run a network, and png
  // files go through libpng: the program itself must not need either (docs/BENCHMARKS.md, start-up)
  const auto ldd = pushtamp::testing_support::RunShell(std::string("ldd ") + PUSHTAMP_CLI);
  ASSERT_EQ(ldd.exit_code(), 0) << ldd.output;
  for (const char* lib : {"libtorch", "libc10", "libopencv_imgcodecs", "libgdal", "libopencv_dnn"}) {
    EXPECT_EQ(ldd.output.find(lib), std::string::npos) << lib << " is linked:\n" << ldd.output;
  }
  // a command without a network runs with the plugin gone; one with a network names the file
  const fs::path scene = Temp("no_torch.json");
  const std::string no_plugin = "env PUSHTAMP_RL_TORCH_PLUGIN=/nonexistent/libpushtamp_rl_torch.so ";
  const auto gen = pushtamp::testing_support::RunShell(no_plugin + PUSHTAMP_CLI + " scene --generate uniform --blocks 3 --out " +
                                                       scene.string());
  EXPECT_EQ(gen.exit_code(), 0) << gen.output;
  const auto demo = pushtamp::testing_support::RunShell(no_plugin + PUSHTAMP_CLI + " demo --out " +
                                                        Temp("no_torch_demo").string());
  EXPECT_NE(demo.exit_code(), 0) << demo.output;
  EXPECT_NE(demo.output.find("/nonexistent/libpushtamp_rl_torch.so"), std::string::npos) << demo.output;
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

// the authors' scene records what its physics left; the census counts it per generator and
// writes its table, json and figure
TEST(Cli, AnAuthorsSceneRecordsWhatPhysicsLeftAndTheCensusCountsIt) {
  const CliRun gen = Cli("scene --generate authors --blocks 4 --seed 7 --json");
  ASSERT_EQ(gen.code, 0) << gen.out;
  const nlohmann::json scene = nlohmann::json::parse(gen.out);
  EXPECT_EQ(scene["provenance"]["generator"], "authors");
  EXPECT_EQ(scene["provenance"]["physics_left"]["resting_on"], nlohmann::json::parse(R"([["block_2", "block_0"]])"));
  const fs::path out = Temp("census");
  fs::remove_all(out);
  const CliRun census = Cli("scene-census --generators authors,uniform --blocks 4 --scenes 8 --seed 0 --json --out " + out.string());
  ASSERT_EQ(census.code, 0) << census.out;
  const nlohmann::json j = nlohmann::json::parse(census.out.substr(census.out.find('{')));
  ASSERT_EQ(j["rows"].size(), 2u);
  for (const nlohmann::json& row : j["rows"]) {
    EXPECT_EQ(row["scenes"], 8);
    EXPECT_EQ(row["cubes_counted"], 32);
    int binned = 0;
    for (const auto& [bin, n] : row["nearest_gap_mm_histogram"].items()) binned += n.get<int>();
    EXPECT_EQ(binned, 32);
    // authors' cubes are pressed together, uniform's at least 1 mm apart
    if (row["generator"] == "authors") {
      EXPECT_GT(row["share_touching"], 0.5);
    }
    if (row["generator"] == "uniform") {
      EXPECT_EQ(row["share_touching"], 0.0);
    }
  }
  for (const char* f : {"census.csv", "census.json", "gaps.png"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(Cli("scene-census --generators sideways --blocks 4 --scenes 1 --out " + out.string()).out.find("sideways"),
            std::string::npos);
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

TEST(Cli, CheckVerdictsComparesBothSolversAndResumesItsFile) {
  const fs::path out = Temp("verdicts.jsonl");
  fs::remove(out);
  const std::string cmd = "check-verdicts --blocks 3,4 --scenes 2 --seed 0 --json --out " + out.string();
  const CliRun r = Cli(cmd);
  ASSERT_EQ(r.code, 0) << r.out;
  // stdout after the progress bar (stderr, merged here)
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  ASSERT_EQ(j["counts"].size(), 2u);
  for (const auto& c : j["counts"]) {
    int d = 0, ref = 0;
    for (const auto& [k, v] : c["default"].items()) d += v.get<int>();
    for (const auto& [k, v] : c["reference"].items()) ref += v.get<int>();
    EXPECT_EQ(d, 2);
    EXPECT_EQ(ref, 2);
    EXPECT_EQ(c["false_solvable_default"], 0) << c.dump();
    EXPECT_EQ(c["false_solvable_reference"], 0) << c.dump();
    EXPECT_GE(c["region_m"].get<double>(), 0.15);
  }
  EXPECT_EQ(j["resumed_scenes"], 0);
  // the same run again reads every scene back from its file
  const CliRun again = Cli(cmd);
  ASSERT_EQ(again.code, 0) << again.out;
  const nlohmann::json k = nlohmann::json::parse(again.out.substr(again.out.find('{')));
  EXPECT_EQ(k["resumed_scenes"], 4);
  EXPECT_EQ(k["counts"], j["counts"]);
  fs::remove(out);
}

TEST(Cli, PerceiveFindsEveryCubeOfNoisyDepthAndAgreesWithTheSolver) {
  const CliRun r = Cli("perceive --scenes 4 --blocks 4,7 --seed 3 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["scenes"], 4);
  EXPECT_EQ(j["cubes"], 4 + 5 + 6 + 7);
  EXPECT_EQ(j["missed"], 0);
  EXPECT_EQ(j["extra"], 0);
  EXPECT_LE(j["position_error_mm"]["max"].get<double>(), 6.0);
  EXPECT_LE(j["yaw_error_deg"]["max"].get<double>(), 6.0);
  EXPECT_EQ(j["verdicts_compared"], 4);
  ASSERT_EQ(j["rows"].size(), 4u);
  for (const auto& row : j["rows"]) EXPECT_EQ(row["cubes"], row["per_cube"].size()) << row.dump();
  // one scene file, its outputs, and bad input
  const fs::path scene = Temp("perceive_scene.json"), out = Temp("perceive_out");
  ASSERT_EQ(Cli("scene --generate interlock --blocks 5 --seed 2 --out " + scene.string()).code, 0);
  const CliRun one = Cli("perceive " + scene.string() + " --no-verdicts --out " + out.string());
  ASSERT_EQ(one.code, 0) << one.out;
  EXPECT_NE(one.out.find("position error"), std::string::npos) << one.out;
  for (const char* f : {"depth_noisy.png", "top_mask.png", "objects.png", "bin.png", "estimated_scene.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_NE(Cli("perceive").code, 0);
  EXPECT_NE(Cli("perceive --scenes 2 --blocks 3,9").code, 0);
}

TEST(Cli, DatasetKeepsOnlyUnsolvableScenes) {
  const fs::path out = Temp("dataset.jsonl");
  // seeds 68-71 of eight uniform cubes: 69 is unsolvable (every sampler exhausted), the others
  // are solved (since the grasp offsets, 98 of seeds 0-99 are; docs/tamp.md)
  const CliRun r = Cli("dataset --blocks 8 --count 4 --first-seed 68 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(out);
  std::string line;
  std::map<unsigned long long, nlohmann::json> kept;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    ASSERT_TRUE(j.contains("seed")) << line;
    kept[j["seed"].get<unsigned long long>()] = j["scene"];
  }
  // independently: each seed's scene as `scene --generate` makes it, solved on its own by `solve`
  // (exit 1: FAILED, every sampler exhausted; 0: SOLVED)
  std::map<unsigned long long, nlohmann::json> unsolvable;
  for (unsigned long long seed = 68; seed <= 71; ++seed) {
    const fs::path scene = Temp("dataset_scene_" + std::to_string(seed) + ".json");
    ASSERT_EQ(Cli("scene --generate uniform --blocks 8 --seed " + std::to_string(seed) + " --out " + scene.string()).code, 0);
    const CliRun solved = Cli("solve " + scene.string() + " --json");
    ASSERT_TRUE(solved.code == 0 || solved.code == 1) << "seed " << seed << ": " << solved.out;
    if (solved.code == 1) unsolvable[seed] = nlohmann::json::parse(std::ifstream(scene));
    fs::remove(scene);
  }
  // the seeds kept are exactly those, each with its scene, and they are the documented one
  std::vector<unsigned long long> kept_seeds, unsolvable_seeds;
  for (const auto& [seed, scene] : kept) kept_seeds.push_back(seed);
  for (const auto& [seed, scene] : unsolvable) unsolvable_seeds.push_back(seed);
  EXPECT_EQ(kept_seeds, unsolvable_seeds);
  EXPECT_EQ(kept_seeds, std::vector<unsigned long long>{69});
  for (const auto& [seed, scene] : kept) {
    if (unsolvable.count(seed)) {
      EXPECT_EQ(scene, unsolvable[seed]) << "seed " << seed;
    }
  }
  fs::remove(out);
}

TEST(Cli, DemoRunsTheHybridLoopToEveryCubeOnThePlate) {
  const fs::path out = pushtamp::testing_support::ProcessTempDir("pushtamp_cli_demo_") / "demo";
  const CliRun r = Cli("demo --json --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  // the default scene is an interlock: the solver alone cannot pick it, the pusher must push first
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_GE(j["pushes"].get<int>(), 1);
  EXPECT_EQ(j["blocks_on_plate"], j["blocks"]);
  EXPECT_EQ(j["blocks"], 5);
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_TRUE(fs::exists(out / "contact_sheet.png"));
  EXPECT_TRUE(fs::exists(out / "final_scene.json"));
}

// --observe depth: the planner plans on the scene estimated from noisy depth, and the json says how
// far that estimate was from the truth (it may fail the pick: exit 0 or 1); truth reports no error
TEST(Cli, HybridObservedFromDepthReportsItsLargestPoseError) {
  const fs::path scene = Temp("hybrid_depth_scene.json");
  ASSERT_EQ(Cli("scene --generate uniform --blocks 4 --seed 5 --out " + scene.string()).code, 0);
  const CliRun depth = Cli("hybrid " + scene.string() + " --pusher none --observe depth --json");
  ASSERT_TRUE(depth.code == 0 || depth.code == 1) << depth.out;
  const nlohmann::json j = nlohmann::json::parse(depth.out.substr(depth.out.find('{')));
  EXPECT_EQ(j["observe"], "depth");
  EXPECT_EQ(j["estimates"], 1);
  EXPECT_GT(j["max_pose_error_m"].get<double>(), 0.0);
  EXPECT_LT(j["max_pose_error_m"].get<double>(), 0.005);
  EXPECT_LT(j["max_rotation_error_rad"].get<double>(), 0.1);
  const CliRun truth = Cli("hybrid " + scene.string() + " --pusher none --json");
  ASSERT_TRUE(truth.code == 0 || truth.code == 1) << truth.out;
  const nlohmann::json t = nlohmann::json::parse(truth.out.substr(truth.out.find('{')));
  EXPECT_EQ(t["observe"], "truth");
  EXPECT_EQ(t["estimates"], 0);
  EXPECT_EQ(t["max_pose_error_m"], 0.0);
  const CliRun bad = Cli("hybrid " + scene.string() + " --observe sonar");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("sonar"), std::string::npos) << bad.out;
}

TEST(Cli, EvaluateWritesAgreeingFilesAndResumesAfterAKill) {
  const fs::path dir = pushtamp::testing_support::ProcessTempDir("pushtamp_cli_evaluate_");
  const std::string args = " --blocks 4,5 --scenes 3 --methods solver,heuristic,random --jobs 2 --no-progress --json";
  fs::remove_all(dir / "whole");
  fs::remove_all(dir / "killed");
  const CliRun whole = Cli("evaluate --out " + (dir / "whole").string() + args);
  ASSERT_EQ(whole.code, 0) << whole.out;
  const nlohmann::json j = nlohmann::json::parse(whole.out.substr(whole.out.find('{')));
  // the csv, the summary and the printed object agree
  std::ifstream csv(dir / "whole" / "results.csv");
  std::string line;
  std::getline(csv, line);
  std::map<std::string, int> ok, n;
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    std::vector<std::string> c;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) c.push_back(cell);
    ASSERT_EQ(c.size(), 10u) << line;
    // no push transit of these runs was cut by the wall-clock safety cap
    EXPECT_EQ(c[8], "0") << line;
    ok[c[2] + "/" + c[1]] += c[3] == "1" ? 1 : 0;
    ++n[c[2] + "/" + c[1]];
  }
  EXPECT_EQ(rows, 18);
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "whole" / "summary.json"));
  for (const auto& [key, count] : n) {
    const std::string method = key.substr(0, key.find('/')), cubes = key.substr(key.find('/') + 1);
    EXPECT_DOUBLE_EQ(summary["success"][method][cubes].get<double>(), static_cast<double>(ok[key]) / count) << key;
    EXPECT_DOUBLE_EQ(j["success"][method][cubes].get<double>(), static_cast<double>(ok[key]) / count) << key;
  }
  EXPECT_GT(fs::file_size(dir / "whole" / "success.png"), 1000u);

  // killed with its workers part way, then run again: the same table
  const std::string killed = std::string(PUSHTAMP_CLI) + " evaluate --out " + (dir / "killed").string() + args;
  const std::string shards = (dir / "killed" / "shards").string();
  pushtamp::testing_support::RunShell("setsid " + killed + " > /dev/null 2>&1 & p=$!; for i in $(seq 3000); do " +
                                      "[ \"$(cat " + shards + "/*.csv 2>/dev/null | wc -l)\" -ge 4 ] && break; sleep 0.02; done; " +
                                      "kill -9 -$p; sleep 0.5");
  const CliRun resumed = Cli("evaluate --out " + (dir / "killed").string() + args);
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  auto text = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  // the kill came before the end: the second run had work left (it says how much was done before)
  const nlohmann::json after = nlohmann::json::parse(std::ifstream(dir / "killed" / "summary.json"));
  EXPECT_GE(after["runs_before_resume"].get<int>(), 4);
  EXPECT_LT(after["runs_before_resume"].get<int>(), 18);
  // seconds differ between runs: compare every column but the last
  auto table = [&](const fs::path& p) {
    std::vector<std::string> out;
    std::stringstream s(text(p));
    std::string l;
    while (std::getline(s, l)) out.push_back(l.substr(0, l.rfind(',')));
    return out;
  };
  EXPECT_EQ(table(dir / "whole" / "results.csv"), table(dir / "killed" / "results.csv"));
}

TEST(Cli, EvaluateUnderMpirunGivesTheSingleProcessTable) {
  // two mpi ranks share the scenes and rank 0 gathers them: the same table as one process
  const fs::path dir = pushtamp::testing_support::ProcessTempDir("pushtamp_cli_mpi_");
  const std::string args = " --blocks 4,5 --scenes 2 --methods solver,heuristic --seed 3 --no-progress --json";
  fs::remove_all(dir / "one");
  fs::remove_all(dir / "mpi");
  const CliRun one = Cli("evaluate --out " + (dir / "one").string() + args);
  ASSERT_EQ(one.code, 0) << one.out;
  const auto mpi = pushtamp::testing_support::RunShell(
      std::string("env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") + PUSHTAMP_MPIRUN +
      " -np 2 --oversubscribe " + PUSHTAMP_CLI + " evaluate --out " + (dir / "mpi").string() + args);
  ASSERT_EQ(mpi.exit_code(), 0) << mpi.output;
  // only rank 0 prints, once
  const nlohmann::json j = pushtamp::testing_support::JsonLineOf(mpi.output);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(mpi.output.find("\"files\"", mpi.output.find("\"files\"") + 1), std::string::npos) << mpi.output;
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "mpi" / "summary.json"));
  EXPECT_EQ(summary["ranks"], 2);
  EXPECT_EQ(summary["runs"], 8);
  // no run of these small scenes comes near the 20 s wall-clock budget: no result was the clock's
  EXPECT_EQ(summary["wall_capped_runs"], 0);
  EXPECT_EQ(j["wall_capped_runs"], 0);
  EXPECT_EQ(j["success"], nlohmann::json::parse(one.out.substr(one.out.find('{')))["success"]);
  // rank 1 did its share: its rows reached rank 0
  EXPECT_TRUE(fs::exists(dir / "mpi" / "shards" / "gathered-rank-1.csv"));
  auto table = [](const fs::path& p) {
    std::ifstream in(p);
    std::vector<std::string> out;
    std::string l;
    while (std::getline(in, l)) out.push_back(l.substr(0, l.rfind(',')));  // all but seconds
    return out;
  };
  EXPECT_EQ(table(dir / "one" / "results.csv"), table(dir / "mpi" / "results.csv"));
  EXPECT_EQ(table(dir / "one" / "results.csv").size(), 9u);
  // --jobs is the single machine's knob; under mpirun it is refused, naming -np
  const auto refused = pushtamp::testing_support::RunShell(
      std::string("env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") + PUSHTAMP_MPIRUN +
      " -np 2 --oversubscribe " + PUSHTAMP_CLI + " evaluate --jobs 2 --out " + (dir / "refused").string() + args);
  EXPECT_NE(refused.exit_code(), 0);
  EXPECT_NE(refused.output.find("-np"), std::string::npos) << refused.output;
}

TEST(Cli, EvaluateRefusesBadInput) {
  const std::string out = " --out " + (pushtamp::testing_support::ProcessTempDir("pushtamp_cli_evaluate_") / "bad").string();
  const CliRun method = Cli("evaluate --methods solver,clever --scenes 1" + out);
  EXPECT_NE(method.code, 0);
  EXPECT_NE(method.out.find("unknown method 'clever'"), std::string::npos) << method.out;
  const CliRun zero = Cli("evaluate --blocks 0 --scenes 1" + out);
  EXPECT_NE(zero.code, 0);
  EXPECT_NE(zero.out.find("--blocks 0"), std::string::npos) << zero.out;
  const CliRun policy = Cli("evaluate --methods learned --policy /nonexistent/p.pt --scenes 1" + out);
  EXPECT_NE(policy.code, 0);
  EXPECT_NE(policy.out.find("/nonexistent/p.pt"), std::string::npos) << policy.out;
  // a folder's rows belong to one set of options: a rerun with another generator is refused, and
  // what the first run wrote is still there
  const std::string folder = (pushtamp::testing_support::ProcessTempDir("pushtamp_cli_evaluate_") / "one_run").string();
  fs::remove_all(folder);
  const CliRun first = Cli("evaluate --blocks 4 --scenes 1 --methods solver --generator cluster --no-progress --out " + folder);
  ASSERT_EQ(first.code, 0) << first.out;
  const CliRun other = Cli("evaluate --blocks 4 --scenes 1 --methods solver --no-progress --out " + folder);
  EXPECT_NE(other.code, 0);
  EXPECT_NE(other.out.find("options.json"), std::string::npos) << other.out;
  EXPECT_NE(other.out.find("another generator (\"cluster\", now \"uniform\")"), std::string::npos) << other.out;
  EXPECT_TRUE(fs::exists(fs::path(folder) / "results.csv"));
  const CliRun same = Cli("evaluate --blocks 4 --scenes 1 --methods solver --generator cluster --no-progress --out " + folder);
  EXPECT_EQ(same.code, 0) << same.out;
  const CliRun unknown = Cli("evaluate --generator spiral --scenes 1" + out);
  EXPECT_NE(unknown.code, 0);
  EXPECT_NE(unknown.out.find("spiral"), std::string::npos) << unknown.out;
}

// a tiny pusher training (narrow cnn, short rollouts) over two interlock scenes
fs::path TinyPusherConfig(const fs::path& dir) {
  fs::create_directories(dir);
  const CliRun data = Cli("dataset --generator interlock --blocks 4 --count 2 --out " + (dir / "d.jsonl").string());
  EXPECT_EQ(data.code, 0) << data.out;
  const nlohmann::json config =
      pushtamp::testing_support::TinyPusherTrainConfig({(dir / "d.jsonl").string()}, 2, 4, 400);
  std::ofstream(dir / "config.json") << config.dump(2);
  return dir / "config.json";
}

TEST(Cli, TrainPusherKilledAndResumedEndsWithTheUninterruptedPolicy) {
  const fs::path dir = pushtamp::testing_support::ProcessTempDir("pushtamp_cli_train_");
  fs::remove_all(dir / "whole");
  fs::remove_all(dir / "killed");
  const fs::path config = TinyPusherConfig(dir);
  const std::string args = " --config " + config.string() + " --no-progress --json";
  const CliRun whole = Cli("train-pusher --out " + (dir / "whole").string() + args);
  ASSERT_EQ(whole.code, 0) << whole.out;
  // killed (SIGKILL, the whole process group) once its metrics hold 5 updates, then resumed until done
  const std::string run = std::string(PUSHTAMP_CLI) + " train-pusher --out " + (dir / "killed").string() + args;
  const std::string metrics = (dir / "killed" / "metrics.csv").string();
  pushtamp::testing_support::RunShell("setsid " + run + " > /dev/null 2>&1 & p=$!; for i in $(seq 2000); do " +
                                      "[ \"$(cat " + metrics + " 2>/dev/null | wc -l)\" -ge 6 ] && break; sleep 0.02; done; " +
                                      "kill -9 -$p; sleep 0.5");
  const CliRun resumed = Cli("train-pusher --resume --out " + (dir / "killed").string() + args);
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  const nlohmann::json j = nlohmann::json::parse(resumed.out.substr(resumed.out.find('{')));
  EXPECT_EQ(j["steps_trained"], 400);
  // the kill came before the end (the resumed run says where its checkpoint stood)
  EXPECT_GT(j["resumed_from_step"].get<int>(), 0);
  EXPECT_LT(j["resumed_from_step"].get<int>(), 400);
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  // the same weights: the torchscript archives are byte for byte the same
  EXPECT_EQ(bytes(dir / "whole" / "policy.pt"), bytes(dir / "killed" / "policy.pt"));
}

}  // namespace
