// train-pusher under mpirun: two ranks' rollouts, one learner; reproducible, and resumed exactly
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

std::string FileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// openmpi refuses root unless told (ci runs as root)
std::string Mpirun2() {
  std::string s = "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none ";
  s += PUSHTAMP_MPIRUN;
  s += " -np 2 --oversubscribe ";
  s += PUSHTAMP_CLI;
  return s;
}

// the learning columns of metrics.csv (update .. epochs), without the clock's
std::string LearningColumns(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    size_t cut = line.size();
    for (int commas = 0, i = 0; i < static_cast<int>(line.size()); ++i) {
      if (line[static_cast<size_t>(i)] == ',' && ++commas == 15) {
        cut = static_cast<size_t>(i);
        break;
      }
    }
    out += line.substr(0, cut) + '\n';
  }
  return out;
}

TEST(TrainPusherMpi, TwoRanksRerunAndKilledRunEndWithTheSameParameters) {
  const fs::path dir = pushtamp::testing_support::ProcessTempDir("pushtamp_train_mpi_");
  for (const char* d : {"a", "b", "killed"}) fs::remove_all(dir / d);
  const CliRun data = Cli("dataset --generator interlock --blocks 4 --count 2 --out " + (dir / "d.jsonl").string());
  ASSERT_EQ(data.code, 0) << data.out;
  // 2 ranks x 2 environments x 4 steps: 16 steps an update, 6 updates
  nlohmann::json config = pushtamp::testing_support::TinyPusherTrainConfig({(dir / "d.jsonl").string()}, 2, 4, 96);
  config["env_threads"] = 1;
  std::ofstream(dir / "config.json") << config.dump(2);
  const std::string args = " --config " + (dir / "config.json").string() + " --no-progress --json";
  const std::string train = Mpirun2() + " train-pusher" + args + " --out ";

  const auto a = pushtamp::testing_support::RunShell(train + (dir / "a").string());
  ASSERT_EQ(a.exit_code(), 0) << a.output;
  const nlohmann::json ja = pushtamp::testing_support::JsonLineOf(a.output);
  ASSERT_TRUE(ja.is_object()) << a.output;
  EXPECT_EQ(ja["ranks"], 2);
  EXPECT_EQ(ja["steps_trained"], 96);
  EXPECT_EQ(ja["updates"], 6);
  // the same seed and ranks: the same parameters, byte for byte, and the same learning
  const auto b = pushtamp::testing_support::RunShell(train + (dir / "b").string());
  ASSERT_EQ(b.exit_code(), 0) << b.output;
  EXPECT_EQ(FileBytes(dir / "a" / "policy.pt"), FileBytes(dir / "b" / "policy.pt"));
  EXPECT_EQ(LearningColumns(dir / "a" / "metrics.csv"), LearningColumns(dir / "b" / "metrics.csv"));

  // killed (SIGKILL: mpirun and both ranks, which openmpi puts in their own process group) once
  // the metrics hold an update, then resumed until done
  const std::string metrics = (dir / "killed" / "metrics.csv").string();
  pushtamp::testing_support::RunShell("setsid " + train + (dir / "killed").string() +
                                      " > /dev/null 2>&1 & p=$!; for i in $(seq 3000); do [ \"$(cat " + metrics +
                                      " 2>/dev/null | wc -l)\" -ge 2 ] && break; sleep 0.01; done; "
                                      "kill -9 -$p $(ps -o pid= --ppid $p); sleep 0.5");
  const auto resumed = pushtamp::testing_support::RunShell(train + (dir / "killed").string() + " --resume");
  ASSERT_EQ(resumed.exit_code(), 0) << resumed.output;
  const nlohmann::json jr = pushtamp::testing_support::JsonLineOf(resumed.output);
  ASSERT_TRUE(jr.is_object()) << resumed.output;
  EXPECT_EQ(jr["steps_trained"], 96);
  // the kill came before the end
  EXPECT_GT(jr["resumed_from_step"].get<int>(), 0);
  EXPECT_LT(jr["resumed_from_step"].get<int>(), 96);
  EXPECT_EQ(FileBytes(dir / "a" / "policy.pt"), FileBytes(dir / "killed" / "policy.pt"));
  EXPECT_EQ(LearningColumns(dir / "a" / "metrics.csv"), LearningColumns(dir / "killed" / "metrics.csv"));
}

}  // namespace
