// pushtamp dataset: random scenes, the unsolvable ones kept (paper, fig. 4), as json lines.
// crash-safe: killed at any moment, a rerun with the same arguments resumes and writes the same file.
#include <sys/prctl.h>
#include <sys/wait.h>

#include <csignal>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/distributed/group.h"
#include "engine/pusher/dataset_progress.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/dropped_scene.h"
#include "engine/scene/scene_json.h"
#include "engine/tamp/solver.h"

namespace pushtamp::app {

namespace {

struct DatasetArgs {
  int blocks = 5;
  int count = 200;
  std::string out;
  std::string generator = "uniform";
  unsigned long long first_seed = 0;
  double time_limit_s = 0;
  bool keep_solvable = false;
  std::string region;
  bool json = false;
};

// the arguments that decide the file's content: a resume needs the same ones
nlohmann::json Fingerprint(const DatasetArgs& a, double limit) {
  return {{"blocks", a.blocks},       {"count", a.count},   {"generator", a.generator},
          {"first_seed", a.first_seed}, {"time_limit_s", limit}, {"keep_solvable", a.keep_solvable},
          {"region", a.region}};
}

// the stats of a line without wall times: a line depends on the seed and arguments only, so a
// resumed run writes the same file as an uninterrupted one (the times are in the summary)
nlohmann::json LineStats(const tamp::Statistics& stats) {
  nlohmann::json j = tamp::StatsJson(stats);
  for (const char* timing : {"search_s", "sample_s", "total_s"}) j.erase(timing);
  return j;
}

struct SceneResult {
  tamp::Status status = tamp::Status::FAILED;
  nlohmann::json stats;  // LineStats: no wall times
  double total_s = 0;
};

// every scene is solved in a process forked from one fork server, which is started before the run
// reads its progress and then allocates nothing. the solver's result depends on the process's
// state: on what earlier solves left behind (the motion planner's random generators are seeded
// from a global sequence) and on the heap's layout (orders of objects by address). solved in the
// run's own process, scene k of a resumed run differed from scene k of an uninterrupted one; a
// worker forked from the server starts from the same state in every run.
class SceneWorkers {
 public:
  SceneWorkers(const tamp::Solver& solver, const DatasetArgs& a, const scene::GeneratorConfig& gen, double limit) {
    int request[2], reply[2];
    if (pipe(request) != 0 || pipe(reply) != 0) throw Error("dataset: pipe failed");
    std::fflush(nullptr);
    server_ = fork();
    if (server_ < 0) throw Error("dataset: fork failed");
    if (server_ == 0) {
      close(request[1]);
      close(reply[0]);
      Serve(request[0], reply[1], solver, a, gen, limit);
    }
    close(request[0]);
    close(reply[1]);
    to_server_ = request[1];
    from_server_ = reply[0];
  }
  ~SceneWorkers() {
    close(to_server_);
    close(from_server_);
    int status = 0;
    waitpid(server_, &status, 0);
  }

  SceneResult Solve(unsigned long long seed) {
    if (!WriteAll(to_server_, &seed, sizeof seed)) throw Error("dataset: the scene server is gone");
    std::uint64_t size = 0;
    if (!ReadAll(from_server_, &size, sizeof size)) throw Error("dataset: the scene server is gone");
    if (size == 0) throw Error("dataset: the solver's process failed on the scene of seed " + std::to_string(seed));
    std::string text(size, '\0');
    if (!ReadAll(from_server_, text.data(), size)) throw Error("dataset: the scene server is gone");
    const nlohmann::json j = nlohmann::json::parse(text);
    SceneResult r;
    r.status = static_cast<tamp::Status>(j.at("status").get<int>());
    r.stats = j.at("stats");
    r.total_s = j.at("total_s").get<double>();
    return r;
  }

 private:
  static bool WriteAll(int fd, const void* data, size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
      const ssize_t n = write(fd, p, size);
      if (n <= 0) return false;
      p += n;
      size -= static_cast<size_t>(n);
    }
    return true;
  }
  static bool ReadAll(int fd, void* data, size_t size) {
    char* p = static_cast<char*>(data);
    while (size > 0) {
      const ssize_t n = read(fd, p, size);
      if (n <= 0) return false;
      p += n;
      size -= static_cast<size_t>(n);
    }
    return true;
  }

  // the server: no heap allocation here, so every worker starts from the same heap
  [[noreturn]] static void Serve(int in, int out, const tamp::Solver& solver, const DatasetArgs& a,
                                 const scene::GeneratorConfig& gen, double limit) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    unsigned long long seed = 0;
    while (ReadAll(in, &seed, sizeof seed)) {
      const pid_t worker = fork();
      if (worker == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        int code = 0;
        try {
          const scene::Scene s = sim::GenerateScene(a.generator, a.blocks, seed, gen);
          const tamp::SolveResult r = solver.solve(s, limit);
          const nlohmann::json j = {
              {"status", static_cast<int>(r.status)}, {"stats", LineStats(r.stats)}, {"total_s", r.stats.total_s}};
          const std::string text = j.dump();
          const std::uint64_t size = text.size();
          if (!WriteAll(out, &size, sizeof size) || !WriteAll(out, text.data(), text.size())) code = 3;
        } catch (const std::exception& e) {
          std::fprintf(stderr, "\ndataset: %s\n", e.what());
          code = 2;
        }
        _exit(code);
      }
      int status = 0;
      if (worker < 0 || waitpid(worker, &status, 0) != worker || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        const std::uint64_t failed = 0;
        WriteAll(out, &failed, sizeof failed);
      }
    }
    _exit(0);
  }

  pid_t server_ = -1;
  int to_server_ = -1, from_server_ = -1;
};

// the line of scene i, or "" when the scene is not kept
std::string SceneLine(const DatasetArgs& a, const scene::GeneratorConfig& gen, double limit, unsigned long long seed,
                      const SceneResult& r) {
  const bool solved = r.status == tamp::Status::SOLVED;
  if (solved && !a.keep_solvable) return "";
  const scene::Scene s = sim::GenerateScene(a.generator, a.blocks, seed, gen);
  const nlohmann::json line = {{"seed", seed},
                               {"generator", a.generator},
                               {"blocks", a.blocks},
                               {"status", tamp::ToString(r.status)},
                               {"time_limit_s", limit},
                               {"stats", r.stats},
                               {"scene", scene::ToJson(s)}};
  return line.dump() + "\n";
}

void Run(const DatasetArgs& a) {
  namespace fs = std::filesystem;
  const tamp::Solver solver;
  const double limit = a.time_limit_s > 0 ? a.time_limit_s : solver.config().time_limit_s;
  scene::GeneratorConfig gen = scene::DefaultGeneratorConfig();
  if (!a.region.empty()) gen.centre_region_m = ParseRegion(a.region, "--region");
  // the fork server first, before mpi (if mpirun started us) has made any thread or connection
  SceneWorkers workers(solver, a, gen, limit);
  // under mpirun, rank r solves scenes r, r + n, ... in rounds of n scenes; rank 0 alone owns the
  // files and appends each round's lines in scene order, so the file is a single process's
  const distributed::Group& group = distributed::Group::World();
  // lines go to OUT.partial, progress to OUT.progress; OUT appears (renamed) only when complete.
  // a rerun with the same arguments continues after the last scene the progress file names.
  const fs::path out_path = a.out, partial = a.out + ".partial", progress_path = a.out + ".progress";
  const nlohmann::json fingerprint = Fingerprint(a, limit);
  pusher::DatasetProgress p;
  // the summary, also for a run that had completed but for removing its progress file
  auto report = [&] {
    nlohmann::json result = {{"out", a.out},           {"count", a.count},         {"blocks", a.blocks},
                             {"generator", a.generator}, {"unsolvable", p.unsolvable}, {"of_which_timeouts", p.timeouts},
                             {"solved", p.solved},     {"time_limit_s", limit},    {"solver_s", p.solver_s},
                             {"ranks", group.size()}};
    PrintResult(a.json, result, [&] {
      std::printf("%d of %d scenes unsolvable (%d by the time limit), written to %s; solver time %.1f s\n",
                  p.unsolvable, a.count, p.timeouts, a.out.c_str(), p.solver_s);
    });
  };
  // rank 0 reads where an interrupted run stopped and tells the other ranks (-1: complete)
  int start = 0;
  std::string resume_error;
  if (group.is_root()) {
    try {
      bool fresh = true;
      if (fs::exists(progress_path)) {
        p = pusher::LoadDatasetProgress(progress_path, fingerprint);
        if (p.next >= a.count && !fs::exists(partial)) {
          // killed between the final rename and the removal of the progress file: complete
          if (fs::exists(out_path)) {
            fs::remove(progress_path);
            start = -1;
          } else {
            p = pusher::DatasetProgress{};  // complete, but the dataset was deleted since: start over
          }
        } else {
          fresh = false;
          if (!fs::exists(partial) || fs::file_size(partial) < p.bytes) {
            throw FileError(partial.string(), "shorter than " + progress_path.string() + " says (" +
                                                  std::to_string(p.bytes) + " bytes); delete both to start over");
          }
          // a line written after the last saved progress belongs to a scene that is redone
          fs::resize_file(partial, p.bytes);
          std::fprintf(stderr, "resuming %s at scene %d of %d\n", a.out.c_str(), p.next + 1, a.count);
        }
      }
      if (fresh && start == 0) {
        std::ofstream(partial, std::ios::trunc);
        pusher::SaveDatasetProgress(progress_path, fingerprint, p);
      }
      if (start == 0) start = p.next;
    } catch (const std::exception& e) {
      resume_error = e.what();
    }
  }
  if (!group.AllOk(resume_error.empty())) {
    if (!resume_error.empty()) throw Error(resume_error);
    throw Error("dataset: rank 0 could not resume (its message is above)");
  }
  start = std::stoi(group.BroadcastFromRoot(std::to_string(start)));
  if (start < 0) {
    if (group.is_root()) report();
    return;
  }
  std::ofstream out;
  if (group.is_root()) {
    out.open(partial, std::ios::app | std::ios::binary);
    if (!out) throw FileError(partial.string(), "cannot write the dataset");
  }
  const int n = group.size();
  for (int round = start; round < a.count; round += n) {
    // this rank's scene of the round, as a json text ("" past the end)
    const int mine = round + group.rank();
    std::string text, error;
    if (mine < a.count) {
      try {
        const SceneResult r = workers.Solve(a.first_seed + static_cast<unsigned long long>(mine));
        text = nlohmann::json{{"status", static_cast<int>(r.status)}, {"stats", r.stats}, {"total_s", r.total_s}}.dump();
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    if (!group.AllOk(error.empty())) {
      throw Error(error.empty() ? "dataset: another rank failed (its message is above); rerun to resume" : error);
    }
    const std::vector<std::string> round_results = group.GatherToRoot(text);
    if (!group.is_root()) continue;
    for (int k = 0; k < n && round + k < a.count; ++k) {
      const int i = round + k;
      const unsigned long long seed = a.first_seed + static_cast<unsigned long long>(i);
      const nlohmann::json j = nlohmann::json::parse(round_results[static_cast<size_t>(k)]);
      SceneResult r;
      r.status = static_cast<tamp::Status>(j.at("status").get<int>());
      r.stats = j.at("stats");
      r.total_s = j.at("total_s").get<double>();
      p.solver_s += r.total_s;
      if (r.status == tamp::Status::SOLVED) {
        ++p.solved;
      } else {
        ++p.unsolvable;
        p.timeouts += r.status == tamp::Status::TIMEOUT;
      }
      const std::string line = SceneLine(a, gen, limit, seed, r);
      if (!line.empty()) {
        out << line;
        out.flush();
        if (!out) throw FileError(partial.string(), "write failed");
        p.bytes = fs::file_size(partial);
      }
      p.next = i + 1;
      pusher::SaveDatasetProgress(progress_path, fingerprint, p);
      // progress bar on stderr
      const int width = 30, done = (i + 1) * width / a.count;
      std::fprintf(stderr, "\r[%s%s] %d/%d  unsolvable %d  solved %d", std::string(done, '#').c_str(),
                   std::string(width - done, '.').c_str(), i + 1, a.count, p.unsolvable, p.solved);
      std::fflush(stderr);
    }
  }
  if (!group.is_root()) return;
  out.close();
  // complete: the dataset replaces OUT in one rename, then the progress file goes
  fs::rename(partial, out_path);
  fs::remove(progress_path);
  std::fprintf(stderr, "\n");
  report();
}

}  // namespace

void RegisterDatasetCommand(CLI::App& app) {
  auto args = std::make_shared<DatasetArgs>();
  CLI::App* cmd = app.add_subcommand("dataset", "random scenes the tamp solver cannot solve, as json lines");
  cmd->add_option("--blocks", args->blocks, "blocks per scene")->check(CLI::Range(1, 8));
  cmd->add_option("--count", args->count, "scenes to generate")->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "json lines file (OUT.partial and OUT.progress while it runs; a rerun resumes)")
      ->required();
  cmd->add_option("--generator", args->generator, "uniform (default), interlock, cluster, dropped or authors (the paper's fig. 9 scenes)")
      ->check(CLI::IsMember({"uniform", "interlock", "cluster", "dropped", "authors"}));
  cmd->add_option("--first-seed", args->first_seed, "seed of the first scene; the others follow");
  cmd->add_option("--time-limit", args->time_limit_s, "seconds per scene (default: tamp.json)")->check(CLI::PositiveNumber);
  cmd->add_option("--region", args->region, "generator centre region X,Y in metres (default scene_defaults.json)");
  cmd->add_flag("--keep-solvable", args->keep_solvable, "write every scene, not only the unsolvable ones");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
