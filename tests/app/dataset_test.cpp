// pushtamp dataset killed with SIGKILL at random moments and rerun: the run resumes after the
// scenes it saved, loses at most the scene in flight, and ends with the same file as an
// uninterrupted run. the seed of the kill times is printed (PUSHTAMP_TEST_SEED repeats a run).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/json_output.h"
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// the cli in a child process, its output to a log file
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string cli = PUSHTAMP_CLI;
    argv.push_back(cli.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv(cli.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int WaitFor(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// eight blocks: about half the scenes are kept as unsolvable, every scene is decided in well
// under a second (no verdict by the 60 s limit), so the file depends on the seeds only
std::vector<std::string> Args(const fs::path& out, int count) {
  return {"dataset", "--blocks", "8", "--count", std::to_string(count), "--keep-solvable", "--time-limit", "60",
          "--first-seed", "11", "--out", out.string()};
}

// scenes saved so far, from the progress file (-1 when there is none)
int Saved(const fs::path& out) {
  const fs::path progress = out.string() + ".progress";
  if (!fs::exists(progress)) return -1;
  try {
    return nlohmann::json::parse(Read(progress))["next"].get<int>();
  } catch (const std::exception&) {
    return -2;  // a torn progress file: the writes are not atomic
  }
}

class DatasetResume : public ::testing::Test {
 protected:
  void SetUp() override {
    // a clean folder for each test (and each --gtest_repeat)
    dir_ = pushtamp::testing_support::ProcessTempDir("dataset_resume");
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    log_ = dir_ / "cli.log";
  }
  fs::path dir_, log_;
};

TEST_F(DatasetResume, KilledAtRandomMomentsEndsWithTheUninterruptedFile) {
  const int count = 40;
  // the uninterrupted run, timed: the kills fall within its duration
  const fs::path reference = dir_ / "reference.jsonl";
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(WaitFor(Spawn(Args(reference, count), log_)), 0) << Read(log_);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string expected = Read(reference);
  ASSERT_EQ(std::count(expected.begin(), expected.end(), '\n'), count);
  EXPECT_EQ(expected.find("TIMEOUT"), std::string::npos) << "a verdict by the clock makes the file irreproducible";
  EXPECT_FALSE(fs::exists(reference.string() + ".progress"));
  EXPECT_FALSE(fs::exists(reference.string() + ".partial"));

  const char* env = std::getenv("PUSHTAMP_TEST_SEED");
  const unsigned seed = env ? static_cast<unsigned>(std::stoul(env)) : std::random_device{}();
  std::printf("kill times seed %u (PUSHTAMP_TEST_SEED=%u repeats them); uninterrupted run %.2f s\n", seed, seed, run_s);
  std::mt19937 rng(seed);
  const fs::path out = dir_ / "killed.jsonl";
  // kills that landed in a run (killed), and those after which saved scenes were resumed (resumed);
  // a run that ends before its kill (the machine got faster) is checked and started over
  int killed = 0, resumed = 0, completed = 0, saved = -1, exit_status = -1;
  double window_s = run_s;
  for (int attempt = 0;; ++attempt) {
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = Spawn(Args(out, count), log_);
    // enough resumes seen, or too many tries on a slow machine: this run goes to the end
    if (resumed >= 6 || attempt >= 40) {
      exit_status = WaitFor(pid);
      break;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(std::uniform_real_distribution<double>(0.0, window_s)(rng)));
    kill(pid, SIGKILL);
    const int status = WaitFor(pid);
    // it finished before the kill, or was killed after its final rename: complete (a progress
    // file left by a kill right after the rename is removed by the next run)
    if (!WIFSIGNALED(status) || fs::exists(out)) {
      if (!WIFSIGNALED(status)) {
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << Read(log_);
      }
      // compared as a whole, not printed: the file is some 150 kB
      EXPECT_TRUE(Read(out) == expected) << "a run that ended on its own after " << killed << " kills differs";
      window_s = std::min(window_s, 0.9 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      fs::remove(out);
      saved = -1;
      ++completed;
      continue;
    }
    ++killed;
    // progress never goes back and is never torn
    const int now = Saved(out);
    EXPECT_NE(now, -2) << "torn progress file after kill " << killed;
    EXPECT_GE(now, saved) << "progress went back after kill " << killed;
    saved = std::max(saved, now);
    resumed += now >= 1 && now < count;
  }
  std::printf("%d kills inside a run, %d of them after saved scenes; %d runs ended before their kill\n", killed,
              resumed, completed);
  ASSERT_TRUE(WIFEXITED(exit_status) && WEXITSTATUS(exit_status) == 0) << Read(log_);
  EXPECT_GE(resumed, 3) << "too few kills landed after saved scenes to test resuming";
  EXPECT_TRUE(Read(out) == expected) << "the file after " << killed << " kills differs from the uninterrupted one";
  EXPECT_FALSE(fs::exists(out.string() + ".progress"));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  // a resume announces itself
  EXPECT_NE(Read(log_).find("resuming " + out.string()), std::string::npos);
}

TEST_F(DatasetResume, OtherArgumentsDoNotTouchAnInterruptedRun) {
  const fs::path out = dir_ / "other.jsonl";
  // stop a run after its first scene is saved
  const pid_t pid = Spawn(Args(out, 40), log_);
  for (int i = 0; i < 6000 && Saved(out) < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  WaitFor(pid);
  const int saved = Saved(out);
  ASSERT_GE(saved, 1) << Read(log_);
  const std::string partial = Read(out.string() + ".partial");
  // a rerun with another count refuses, naming the progress file, and changes nothing
  fs::remove(log_);
  const int status = WaitFor(Spawn(Args(out, 41), log_));
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0);
  EXPECT_NE(Read(log_).find(out.string() + ".progress"), std::string::npos) << Read(log_);
  EXPECT_NE(Read(log_).find("other arguments"), std::string::npos) << Read(log_);
  EXPECT_EQ(Read(out.string() + ".partial"), partial);
  EXPECT_EQ(Saved(out), saved);
  // the same arguments finish it
  EXPECT_EQ(WaitFor(Spawn(Args(out, 40), log_)), 0) << Read(log_);
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace

namespace {

// the dataset over mpirun's ranks is the single process's file, byte for byte
TEST(DatasetMpi, TwoRanksWriteTheSingleProcessFile) {
  const fs::path dir = pushtamp::testing_support::ProcessTempDir("pushtamp_dataset_mpi_");
  for (const char* f : {"one.jsonl", "mpi.jsonl"}) fs::remove(dir / f);
  // interlocks: unsolvable, so every scene writes a line; --keep-solvable keeps the rest too
  const std::string args = " dataset --blocks 5 --count 5 --generator interlock --keep-solvable --json --out ";
  const auto one = pushtamp::testing_support::RunShell(std::string(PUSHTAMP_CLI) + args + (dir / "one.jsonl").string());
  ASSERT_EQ(one.exit_code(), 0) << one.output;
  const auto mpi = pushtamp::testing_support::RunShell(
      std::string("env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") + PUSHTAMP_MPIRUN +
      " -np 2 --oversubscribe " + PUSHTAMP_CLI + args + (dir / "mpi.jsonl").string());
  ASSERT_EQ(mpi.exit_code(), 0) << mpi.output;
  const nlohmann::json j = pushtamp::testing_support::JsonLineOf(mpi.output);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["ranks"], 2);
  EXPECT_EQ(j["unsolvable"].get<int>() + j["solved"].get<int>(), 5);
  EXPECT_EQ(Read(dir / "one.jsonl"), Read(dir / "mpi.jsonl"));
  const std::string lines = Read(dir / "mpi.jsonl");
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 5);
  EXPECT_FALSE(fs::exists(dir / "mpi.jsonl.progress"));
}

}  // namespace
