// pushtamp check-verdicts: the default solver against the reference solver (tamp-reference.json)
// on the same random scenes; every SOLVED plan of either is executed in bullet (issue 15)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/pddl/search.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/authors_scene.h"
#include "engine/tamp/execution.h"
#include "engine/tamp/solver.h"

namespace pushtamp::app {

namespace {

struct CheckArgs {
  std::string blocks = "5,6,7,8";
  int scenes = 20;
  unsigned long long seed = 0;
  double region_m = 0.15;
  double region_step_m = 0.01;
  double time_limit_s = 0;            // 0: tamp.json's
  double reference_time_limit_s = 0;  // 0: tamp-reference.json's
  std::string default_config;         // "": assets/config/tamp.json
  std::string out;                    // json lines, one per scene; resumed when it exists
  std::string generator = "uniform";  // or "authors" (their fig. 9 scenes; no region)
  bool json = false;
};

// one solver's verdict on a scene, and what executing its plan gave
struct Verdict {
  std::string status;
  bool executed_ok = false;  // SOLVED, and its execution succeeded (tamp::ExecutionResult::succeeded)
  std::string problem;       // the first execution problem
  double cpu_s = 0;
};

Verdict Judge(const tamp::Solver& solver, const scene::Scene& s, double limit) {
  Verdict v;
  const double c0 = pddl::ThreadCpuSeconds();
  const tamp::SolveResult r = solver.solve(s, limit);
  v.cpu_s = pddl::ThreadCpuSeconds() - c0;
  v.status = tamp::ToString(r.status);
  if (!r.solved()) return v;
  const tamp::ExecutionResult e = tamp::ExecutePlan(solver.model(), s, r, motion::DefaultMotionConfig());
  v.executed_ok = e.succeeded();
  if (!e.problems.empty()) v.problem = e.problems.front();
  return v;
}

nlohmann::json VerdictJson(const Verdict& v) {
  return {{"status", v.status}, {"executed_ok", v.executed_ok}, {"problem", v.problem}, {"cpu_s", v.cpu_s}};
}

Verdict VerdictFrom(const nlohmann::json& j) {
  Verdict v;
  v.status = j.at("status").get<std::string>();
  v.executed_ok = j.at("executed_ok").get<bool>();
  v.problem = j.at("problem").get<std::string>();
  v.cpu_s = j.at("cpu_s").get<double>();
  return v;
}

// the smallest square region, from region_m up in steps, in which every scene of the count can
// be generated (non-overlapping placement is infeasible for many cubes in a small square)
double RegionFor(int blocks, const CheckArgs& a, const scene::GeneratorConfig& base) {
  for (int step = 0;; ++step) {
    // in whole millimetres, so the side printed and stored is the side used
    const double r = std::round((a.region_m + step * a.region_step_m) * 1000.0) / 1000.0;
    if (r > 0.26 + 1e-9) break;
    scene::GeneratorConfig g = base;
    g.centre_region_m = Eigen::Vector2d(r, r);
    bool all = true;
    for (int i = 0; i < a.scenes && all; ++i) {
      try {
        scene::GenerateUniform(blocks, a.seed + static_cast<unsigned long long>(i), g);
      } catch (const Error&) {
        all = false;
      }
    }
    if (all) return r;
  }
  throw Error("check-verdicts: " + std::to_string(blocks) + " cubes do not fit a square region up to 0.26 m");
}

struct CountSummary {
  double region_m = 0;
  std::map<std::string, int> default_verdicts, reference_verdicts;
  int false_unsolvable = 0;         // default FAILED/TIMEOUT, reference solved and executed
  int false_solvable_default = 0;   // a SOLVED default plan that does not execute
  int false_solvable_reference = 0;
  int reference_missed = 0;         // default solved (and executed), reference did not solve
  std::vector<unsigned long long> disagreements;
  std::vector<double> default_solved_cpu, default_failed_cpu;
};

// the upper median (the middle element of an odd count, the upper of the two middle ones)
double UpperMedian(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void Run(const CheckArgs& a) {
  std::vector<int> counts;
  for (double b : ParseNumberList(a.blocks, "--blocks")) {
    if (b < 1 || b > 16 || b != static_cast<int>(b)) throw Error("--blocks: expected whole counts in [1, 16]");
    counts.push_back(static_cast<int>(b));
  }
  const tamp::Solver base;
  const tamp::Solver solver = a.default_config.empty()
                                  ? base
                                  : tamp::Solver(base.model(), tamp::BinPickingFiles::LoadDefault(),
                                                 tamp::LoadTampConfig(a.default_config), motion::DefaultMotionConfig());
  const std::string default_name = a.default_config.empty() ? "tamp.json" : a.default_config;
  const tamp::Solver reference(base.model(), tamp::BinPickingFiles::LoadDefault(), tamp::ReferenceTampConfig(),
                               motion::DefaultMotionConfig());
  const double limit = a.time_limit_s > 0 ? a.time_limit_s : solver.config().time_limit_s;
  const double ref_limit = a.reference_time_limit_s > 0 ? a.reference_time_limit_s : reference.config().time_limit_s;
  const scene::GeneratorConfig gen = scene::DefaultGeneratorConfig();

  // results of an earlier run of the same file (a kill loses at most the scene in progress)
  std::map<std::pair<int, unsigned long long>, nlohmann::json> done;
  if (!a.out.empty()) {
    std::ifstream in(a.out);
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      try {
        const nlohmann::json j = nlohmann::json::parse(line);
        done[{j.at("blocks").get<int>(), j.at("seed").get<unsigned long long>()}] = j;  // the last line wins
      } catch (const std::exception&) {
        std::fprintf(stderr, "%s:%d: skipped an unreadable line (a run cut off while writing it?)\n", a.out.c_str(), line_no);
      }
    }
  }
  std::ofstream out;
  if (!a.out.empty()) {
    out.open(a.out, std::ios::app);
    if (!out) throw FileError(a.out, "cannot write the results");
  }

  std::map<int, CountSummary> summary;
  const int total = static_cast<int>(counts.size()) * a.scenes;
  int finished = 0, resumed = 0;
  for (int blocks : counts) {
    CountSummary& c = summary[blocks];
    const bool authors = a.generator == "authors";
    c.region_m = authors ? gen.authors.square_m : RegionFor(blocks, a, gen);
    scene::GeneratorConfig g = gen;
    g.centre_region_m = Eigen::Vector2d(c.region_m, c.region_m);
    for (int i = 0; i < a.scenes; ++i) {
      const unsigned long long seed = a.seed + static_cast<unsigned long long>(i);
      Verdict d, r;
      auto it = done.find({blocks, seed});
      // a scene done before: its reference verdict is kept (the default is solved again when the
      // file was made with another default configuration)
      const bool have = it != done.end() && it->second.value("region_m", -1.0) == c.region_m &&
                        it->second.value("generator", "uniform") == a.generator &&
                        it->second.value("reference_time_limit_s", -1.0) == ref_limit;
      if (have && it->second.value("default_config", "") == default_name && it->second.value("time_limit_s", -1.0) == limit) {
        d = VerdictFrom(it->second.at("default"));
        r = VerdictFrom(it->second.at("reference"));
        ++resumed;
      } else {
        const scene::Scene s = authors ? sim::GenerateAuthors(blocks, seed, gen) : scene::GenerateUniform(blocks, seed, g);
        d = Judge(solver, s, limit);
        r = have ? VerdictFrom(it->second.at("reference")) : Judge(reference, s, ref_limit);
        if (out.is_open()) {
          const nlohmann::json line = {{"blocks", blocks},          {"seed", seed},
                                       {"region_m", c.region_m},    {"default", VerdictJson(d)},
                                       {"reference", VerdictJson(r)}, {"time_limit_s", limit},
                                       {"reference_time_limit_s", ref_limit}, {"default_config", default_name},
                                       {"generator", a.generator}};
          out << line.dump() << "\n";
          out.flush();
        }
      }
      ++c.default_verdicts[d.status];
      ++c.reference_verdicts[r.status];
      const bool d_solved = d.status == "SOLVED", r_solved = r.status == "SOLVED";
      const bool false_unsolvable = !d_solved && r_solved && r.executed_ok;
      c.false_unsolvable += false_unsolvable;
      c.false_solvable_default += d_solved && !d.executed_ok;
      c.false_solvable_reference += r_solved && !r.executed_ok;
      c.reference_missed += d_solved && d.executed_ok && !r_solved;
      if (d_solved != r_solved || (d_solved && !d.executed_ok) || (r_solved && !r.executed_ok)) {
        c.disagreements.push_back(seed);
      }
      (d_solved ? c.default_solved_cpu : c.default_failed_cpu).push_back(d.cpu_s);
      ++finished;
      // progress bar on stderr
      const int width = 30, filled = finished * width / std::max(1, total);
      std::fprintf(stderr, "\r[%s%s] %d/%d  %d cubes  false unsolvable %d  false solvable %d", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), finished, total, blocks, c.false_unsolvable,
                   c.false_solvable_default + c.false_solvable_reference);
      std::fflush(stderr);
    }
  }
  std::fprintf(stderr, "\n");

  nlohmann::json per = nlohmann::json::array();
  for (const auto& [blocks, c] : summary) {
    per.push_back({{"blocks", blocks},
                   {"scenes", a.scenes},
                   {"region_m", c.region_m},
                   {"default", c.default_verdicts},
                   {"reference", c.reference_verdicts},
                   {"false_unsolvable", c.false_unsolvable},
                   {"false_solvable_default", c.false_solvable_default},
                   {"false_solvable_reference", c.false_solvable_reference},
                   {"reference_missed", c.reference_missed},
                   {"disagreement_seeds", c.disagreements},
                   {"default_solved_cpu_median_s", UpperMedian(c.default_solved_cpu)},
                   {"default_unsolved_cpu_median_s", UpperMedian(c.default_failed_cpu)}});
  }
  const nlohmann::json result = {{"default_config", default_name}, {"generator", a.generator}, {"first_seed", a.seed},   {"scenes_per_count", a.scenes}, {"time_limit_s", limit},
                                 {"reference_time_limit_s", ref_limit}, {"resumed_scenes", resumed},
                                 {"counts", per}};
  PrintResult(a.json, result, [&] {
    std::printf("default (%s, %.0f s) vs reference (tamp-reference.json, %.0f s), %d scenes per count from seed %llu\n",
                default_name.c_str(), limit, ref_limit, a.scenes, a.seed);
    auto verdicts = [](const std::map<std::string, int>& m) {
      std::ostringstream s;
      s << "S " << (m.count("SOLVED") ? m.at("SOLVED") : 0) << " F " << (m.count("FAILED") ? m.at("FAILED") : 0) << " T "
        << (m.count("TIMEOUT") ? m.at("TIMEOUT") : 0);
      return s.str();
    };
    std::printf("cubes  region  default          reference        false-unsolv  false-solv(d/r)  ref-missed  seeds\n");
    for (const auto& [blocks, c] : summary) {
      std::string seeds;
      for (unsigned long long s : c.disagreements) {
        if (!seeds.empty()) seeds += ',';
        seeds += std::to_string(s);
      }
      std::printf("%5d  %.2f m  %-15s  %-15s  %12d  %7d/%-7d  %10d  %s\n", blocks, c.region_m, verdicts(c.default_verdicts).c_str(),
                  verdicts(c.reference_verdicts).c_str(), c.false_unsolvable, c.false_solvable_default,
                  c.false_solvable_reference, c.reference_missed, seeds.empty() ? "-" : seeds.c_str());
    }
  });
}

}  // namespace

void RegisterCheckVerdictsCommand(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand("check-verdicts", "the default tamp solver against the reference solver on random scenes");
  cmd->add_option("--blocks", args->blocks, "cube counts, e.g. 5,6,7,8");
  cmd->add_option("--scenes", args->scenes, "scenes per count")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "seed of the first scene of each count; the others follow");
  cmd->add_option("--region-m", args->region_m,
                  "side of the centred square the cube footprints lie in (grown in 1 cm steps where a count does not fit)")
      ->check(CLI::Range(0.05, 0.26));
  cmd->add_option("--time-limit", args->time_limit_s, "default solver, seconds per scene (default: tamp.json)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--reference-time-limit", args->reference_time_limit_s,
                  "reference solver, seconds per scene (default: tamp-reference.json)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--default-config", args->default_config, "the default side's tamp json (default: assets/config/tamp.json)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "json lines, one per scene; an existing file is resumed");
  cmd->add_option("--generator", args->generator,
                  "uniform (default: apart, in the smallest square from --region-m up) or authors (the paper's fig. 9 "
                  "scenes: spawned at once, overlapping, settled)")
      ->check(CLI::IsMember({"uniform", "authors"}));
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
