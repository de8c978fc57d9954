// pushtamp dataset: random scenes, the unsolvable ones kept (paper, fig. 4), as json lines
#include <cstdio>
#include <fstream>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/scene/scene_generators.h"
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

void Run(const DatasetArgs& a) {
  const tamp::Solver solver;
  const double limit = a.time_limit_s > 0 ? a.time_limit_s : solver.config().time_limit_s;
  scene::GeneratorConfig gen = scene::DefaultGeneratorConfig();
  if (!a.region.empty()) gen.centre_region_m = ParseRegion(a.region, "--region");
  std::ofstream out(a.out);
  if (!out) throw FileError(a.out, "cannot write the dataset");
  int unsolvable = 0, solved = 0, timeouts = 0;
  double total_s = 0;
  for (int i = 0; i < a.count; ++i) {
    const unsigned long long seed = a.first_seed + static_cast<unsigned long long>(i);
    const scene::Scene s = scene::Generate(a.generator, a.blocks, seed, gen);
    const tamp::SolveResult r = solver.solve(s, limit);
    total_s += r.stats.total_s;
    if (r.solved()) {
      ++solved;
    } else {
      ++unsolvable;
      timeouts += r.status == tamp::Status::TIMEOUT;
    }
    if (!r.solved() || a.keep_solvable) {
      nlohmann::json line = {{"seed", seed},
                             {"generator", a.generator},
                             {"blocks", a.blocks},
                             {"status", tamp::ToString(r.status)},
                             {"time_limit_s", limit},
                             {"stats", tamp::StatsJson(r.stats)},
                             {"scene", scene::ToJson(s)}};
      out << line.dump() << "\n";
      out.flush();
    }
    // progress bar on stderr
    const int width = 30, done = (i + 1) * width / a.count;
    std::fprintf(stderr, "\r[%s%s] %d/%d  unsolvable %d  solved %d", std::string(done, '#').c_str(),
                 std::string(width - done, '.').c_str(), i + 1, a.count, unsolvable, solved);
    std::fflush(stderr);
  }
  std::fprintf(stderr, "\n");
  nlohmann::json result = {{"out", a.out},           {"count", a.count},       {"blocks", a.blocks},
                           {"generator", a.generator}, {"unsolvable", unsolvable}, {"of_which_timeouts", timeouts},
                           {"solved", solved},       {"time_limit_s", limit},  {"solver_s", total_s}};
  PrintResult(a.json, result, [&] {
    std::printf("%d of %d scenes unsolvable (%d by the time limit), written to %s; solver time %.1f s\n", unsolvable,
                a.count, timeouts, a.out.c_str(), total_s);
  });
}

}  // namespace

void RegisterDatasetCommand(CLI::App& app) {
  auto args = std::make_shared<DatasetArgs>();
  CLI::App* cmd = app.add_subcommand("dataset", "random scenes the tamp solver cannot solve, as json lines");
  cmd->add_option("--blocks", args->blocks, "blocks per scene")->check(CLI::Range(1, 8));
  cmd->add_option("--count", args->count, "scenes to generate")->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "json lines file")->required();
  cmd->add_option("--generator", args->generator, "uniform (default) or interlock")
      ->check(CLI::IsMember({"uniform", "interlock"}));
  cmd->add_option("--first-seed", args->first_seed, "seed of the first scene; the others follow");
  cmd->add_option("--time-limit", args->time_limit_s, "seconds per scene (default: tamp.json)")->check(CLI::PositiveNumber);
  cmd->add_option("--region", args->region, "generator centre region X,Y in metres (default scene_defaults.json)");
  cmd->add_flag("--keep-solvable", args->keep_solvable, "write every scene, not only the unsolvable ones");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
