#include "engine/hybrid/evaluation.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/distributed/group.h"
#include "engine/hybrid/hybrid_planner.h"
#include "engine/hybrid/hybrid_world.h"
#include "engine/plot/plot.h"
#include "engine/rl/metrics.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"
#include "engine/sim/authors_scene.h"
#include "engine/sim/dropped_scene.h"
#include "engine/sim/world.h"

namespace pushtamp::hybrid {

namespace fs = std::filesystem;

namespace {
const std::set<std::string> kMethods = {"solver", "learned", "random", "heuristic"};
}  // namespace

namespace internal {

// a depth run's rows have the pose errors and why perception failed before the seconds (still the
// last column); a truth run's rows are as they were before --observe
std::string RowLine(const EvaluateRow& r, bool pose_errors) {
  std::ostringstream s;
  s << r.seed << ',' << r.cubes << ',' << r.method << ',' << (r.success ? 1 : 0) << ',' << r.pushes << ','
    << r.invalid_pushes << ',' << r.blocks_on_plate << ',' << r.status << ',' << r.transit_wall_capped << ',';
  if (pose_errors) {
    std::string why = r.perception;
    std::replace(why.begin(), why.end(), ',', ';');
    s << std::fixed << std::setprecision(6) << r.max_pose_error_m << ',' << r.max_rotation_error_rad << ',' << why << ',';
  }
  s << std::fixed << std::setprecision(3) << r.seconds;
  return s.str();
}

std::string Header(bool pose_errors) {
  return std::string("seed,cubes,method,success,pushes,invalid_pushes,blocks_on_plate,status,transit_wall_capped,") +
         (pose_errors ? "max_pose_error_m,max_rotation_error_rad,perception," : "") + "seconds";
}

// complete rows of every shard; a line cut by a kill is skipped (so is a row of the other
// --observe's width, which options.json keeps out of a folder; a depth row from before the
// perception column has 12 cells)
std::map<std::string, EvaluateRow> ReadShards(const fs::path& dir, bool pose_errors) {
  std::map<std::string, EvaluateRow> rows;
  if (!fs::exists(dir)) return rows;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".csv") continue;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> c;
      std::stringstream s(line);
      std::string cell;
      while (std::getline(s, cell, ',')) c.push_back(cell);
      // getline drops an empty last cell, never an empty inner one: seconds is always there
      const bool width_ok = pose_errors ? (c.size() == 12u || c.size() == 13u) : c.size() == 10u;
      if (!width_ok || !kMethods.count(c[2])) continue;
      try {
        EvaluateRow r;
        r.seed = std::stoull(c[0]);
        r.cubes = std::stoi(c[1]);
        r.method = c[2];
        r.success = c[3] == "1";
        r.pushes = std::stoi(c[4]);
        r.invalid_pushes = std::stoi(c[5]);
        r.blocks_on_plate = std::stoi(c[6]);
        r.status = c[7];
        r.transit_wall_capped = std::stoi(c[8]);
        if (pose_errors) {
          r.max_pose_error_m = std::stod(c[9]);
          r.max_rotation_error_rad = std::stod(c[10]);
          if (c.size() == 13u) r.perception = c[11];
        }
        r.seconds = std::stod(c.back());
        rows[std::to_string(r.cubes) + "," + std::to_string(r.seed) + "," + r.method] = r;
      } catch (const std::exception&) {
        continue;
      }
    }
  }
  return rows;
}

std::string RunStatus(StepStatus status, bool perception_failed, const tamp::ExecutionResult* execution) {
  if (perception_failed) return "PERCEPTION_FAILED";
  // a run the execution failed names its failure (slip, grasp_missed, ...: engine/execute)
  if (status == StepStatus::FAILED && execution && !execution->succeeded()) return execution->status();
  return ToString(status);
}

}  // namespace internal

using internal::Header;
using internal::ReadShards;
using internal::RowLine;

namespace {

struct Item {
  int cubes = 0;
  int index = 0;
  uint64_t seed = 0;
  double region_m = 0;
  std::string method;
  std::string key() const { return std::to_string(cubes) + "," + std::to_string(seed) + "," + method; }
};

// the scene of an item from the run's generator, settled in physics with the robot at home
scene::Scene MakeScene(const Item& item, const EvaluateOptions& o, const HybridWorld& world) {
  // the item's region is the uniform generator's centred square, or the square cubes are dropped over
  scene::GeneratorConfig g = scene::DefaultGeneratorConfig();
  scene::Scene s;
  if (o.generator == "cluster") {
    s = scene::GenerateCluster(item.cubes, item.seed, g);
  } else if (o.generator == "authors") {
    s = sim::GenerateAuthors(item.cubes, item.seed, g);
  } else if (o.generator == "dropped") {
    g.drop.square_m = item.region_m;
    s = sim::GenerateDropped(item.cubes, item.seed, g);
  } else {
    g.centre_region_m = {item.region_m, item.region_m};
    s = scene::GenerateUniform(item.cubes, item.seed, g);
  }
  sim::World sim(s, &world.model->tree);
  sim.SetRobotPositions(world.oracle->Home(s));
  sim.Settle(o.settle_s);
  sim.ReadBack(s);
  return s;
}

// runs the items given to worker k of n, appending each result to its shard; after_row (if set)
// is told how many rows this worker has written
void RunWorker(const std::vector<Item>& items, const std::set<std::string>& done, const EvaluateOptions& o, int k, int n,
               const std::function<void(int)>& after_row = {}) {
  const fs::path shard = o.out_dir / "shards" / ("worker-" + std::to_string(k) + ".csv");
  // a line cut by a kill gets its end, so the next row starts on a line of its own
  if (fs::exists(shard) && fs::file_size(shard) > 0) {
    std::ifstream in(shard, std::ios::binary);
    in.seekg(-1, std::ios::end);
    char last = 0;
    in.get(last);
    if (last != '\n') std::ofstream(shard, std::ios::app) << '\n';
  }
  std::ofstream out(shard, std::ios::app);
  if (!out) throw FileError(shard.string(), "cannot append results");
  HybridWorld world = HybridWorld::Observing(o.observe, o.tamp_config);
  const pusher::PusherGeometry geometry = pusher::PusherGeometry::Default();
  std::map<std::string, std::unique_ptr<pusher::Pusher>> pushers;
  for (const std::string& m : o.methods) {
    if (m == "solver") continue;
    pusher::PusherOptions p;
    p.kind = m;
    p.policy = o.policy;
    pushers[m] = pusher::MakePusher(p, geometry);
  }
  HybridConfig config;
  config.budget_s = o.budget_s;
  config.max_pushes = o.max_pushes;
  const std::string execution = internal::ExecutionName(o);
  config.execute = execution != "none";
  if (config.execute) config.execution = execute::ExecutionModeByName(execution);
  int written = 0;
  // the methods of one scene come one after another: its scene is made once (a dropped scene
  // costs up to a second of physics); the scene depends only on the item's count and seed
  std::pair<uint64_t, int> made_for{0, -1};
  scene::Scene s;
  for (size_t i = static_cast<size_t>(k); i < items.size(); i += static_cast<size_t>(n)) {
    const Item& item = items[i];
    if (done.count(item.key())) continue;
    if (made_for != std::make_pair(item.seed, item.cubes)) {
      s = MakeScene(item, o, world);
      made_for = {item.seed, item.cubes};
      if (o.save_scenes) {
        const fs::path scene_file = o.out_dir / "scenes" / (std::to_string(item.cubes) + "-" + std::to_string(item.seed) + ".json");
        fs::create_directories(scene_file.parent_path());
        scene::SaveScene(s, scene_file, false);
      }
    }
    pusher::Pusher* pusher = item.method == "solver" ? nullptr : pushers.at(item.method).get();
    HybridPlanner planner(*world.oracle, pusher, config, item.seed);
    // --observe depth: each run's noise from its scene seed, the same for every method
    std::optional<DepthEstimator> estimator;
    if (o.observe == "depth") planner.set_estimator(&estimator.emplace(*world.oracle, item.seed));
    planner.initialize(s);
    planner.search();
    EvaluateRow r;
    r.seed = item.seed;
    r.cubes = item.cubes;
    r.method = item.method;
    r.success = planner.status() == StepStatus::SOLVED;
    r.pushes = static_cast<int>(planner.pushes().size());
    r.invalid_pushes = planner.invalid_pushes();
    r.blocks_on_plate = planner.blocks_on_plate();
    r.status = internal::RunStatus(planner.status(), planner.perception_failed(),
                                   planner.execution() ? &*planner.execution() : nullptr);
    for (const pusher::EpisodePush& p : planner.pushes()) r.transit_wall_capped += p.transit_wall_capped ? 1 : 0;
    r.seconds = planner.elapsed_s();
    r.max_pose_error_m = planner.pose_errors().max_position_error_m;
    r.max_rotation_error_rad = planner.pose_errors().max_rotation_error_rad;
    if (planner.perception_failed()) r.perception = planner.outcome();
    out << RowLine(r, o.observe == "depth") << '\n';
    out.flush();
    if (!out) throw FileError(shard.string(), "write failed");
    if (after_row) after_row(++written);
  }
}

struct Interval {
  double p = 0, lo = 0, hi = 0;
};

// wilson score interval, 95 %
Interval Wilson(int successes, int n) {
  if (n == 0) return {};
  const double z = 1.959963984540054, p = static_cast<double>(successes) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n)) / (1 + z2n);
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

plot::Colour MethodColour(const std::string& m) {
  if (m == "solver") return plot::Colour::kOrange;
  if (m == "learned") return plot::Colour::kBlue;
  if (m == "random") return plot::Colour::kPurple;
  return plot::Colour::kGreen;
}

}  // namespace

const std::map<int, std::pair<int, int>>& AuthorsFig9() {
  static const std::map<int, std::pair<int, int>> fig9 = {{4, {97, 100}}, {5, {96, 100}}, {6, {77, 98}}, {7, {31, 72}}, {8, {12, 39}}};
  return fig9;
}

uint64_t SceneSeed(uint64_t seed, int cubes, int index) {
  return seed * 1000000ULL + static_cast<uint64_t>(cubes) * 10000ULL + static_cast<uint64_t>(index);
}

double RegionFor(int cubes, const std::vector<uint64_t>& seeds, double start_region_m) {
  for (int step = 0; step <= 30; ++step) {
    const double side = start_region_m + 0.01 * step;
    scene::GeneratorConfig g = scene::DefaultGeneratorConfig();
    g.centre_region_m = {side, side};
    bool all = true;
    for (uint64_t s : seeds) {
      try {
        scene::GenerateUniform(cubes, s, g);
      } catch (const Error&) {
        all = false;
        break;
      }
    }
    if (all) return side;
  }
  throw Error("evaluate: no centred square up to " + std::to_string(start_region_m + 0.3) + " m holds " +
              std::to_string(cubes) + " cubes");
}

nlohmann::json Evaluate(const EvaluateOptions& o) {
  if (o.blocks.empty()) throw Error("evaluate: --blocks is empty");
  for (int b : o.blocks) {
    if (b < 1 || b > 8) throw Error("evaluate: --blocks " + std::to_string(b) + " is outside 1..8");
  }
  if (o.scenes < 1) throw Error("evaluate: --scenes must be >= 1");
  if (o.jobs < 1) throw Error("evaluate: --jobs must be >= 1");
  if (o.methods.empty()) throw Error("evaluate: --methods is empty");
  for (const std::string& m : o.methods) {
    if (!kMethods.count(m)) throw Error("evaluate: unknown method '" + m + "' (expected solver, learned, random, heuristic)");
  }
  if (o.out_dir.empty()) throw Error("evaluate: --out is required");
  if (o.generator != "uniform" && o.generator != "dropped" && o.generator != "cluster" && o.generator != "authors") {
    throw Error("evaluate: unknown --generator '" + o.generator + "' (expected uniform, dropped, cluster or authors)");
  }
  if (!o.execution.empty() && o.execution != "physical" && o.execution != "kinematic" && o.execution != "none") {
    throw Error("evaluate: unknown --execution '" + o.execution + "' (expected physical, kinematic or none)");
  }
  // a bad solver file fails now, naming its field, not in every worker
  if (!o.tamp_config.empty()) tamp::LoadTampConfig(o.tamp_config);
  if (o.observe != "truth" && o.observe != "depth") {
    throw Error("evaluate: unknown --observe '" + o.observe + "' (expected truth or depth)");
  }
  const distributed::Group& group = distributed::Group::World();
  if (group.size() > 1 && o.jobs != 1) {
    throw Error("evaluate: under mpirun every rank is one worker: leave --jobs at 1 and choose the ranks with -np");
  }
  // a bad policy fails now, not in every worker. with worker processes only its presence is
  // checked here: loading it would start torch's thread pool, which a fork does not survive
  for (const std::string& m : o.methods) {
    if (m != "learned") continue;
    const std::string path = o.policy.empty() ? pusher::DefaultPolicyPath() : o.policy;
    if (!fs::exists(path)) throw FileError(path, "no such policy file (--policy)");
    if (o.jobs == 1) {
      pusher::PusherOptions p;
      p.policy = path;
      pusher::MakePusher(p, pusher::PusherGeometry::Default());
    }
  }

  // the scenes: per count a region and the seeds, the same for every method
  std::vector<Item> items;
  nlohmann::json regions = nlohmann::json::object();
  for (int cubes : o.blocks) {
    std::vector<uint64_t> seeds;
    for (int i = 0; i < o.scenes; ++i) seeds.push_back(SceneSeed(o.seed, cubes, i));
    // the cluster generator has no region: its shape decides the extent; the authors' square is
    // their own (scene_defaults.json)
    const double region = o.generator == "uniform" ? RegionFor(cubes, seeds, o.start_region_m)
                          : o.generator == "dropped" ? o.start_region_m
                                                     : 0.0;
    regions[std::to_string(cubes)] = o.generator == "cluster"   ? nlohmann::json(nullptr)
                                     : o.generator == "authors" ? nlohmann::json(scene::DefaultGeneratorConfig().authors.square_m)
                                                                : nlohmann::json(region);
    for (int i = 0; i < o.scenes; ++i) {
      for (const std::string& m : o.methods) items.push_back({cubes, i, seeds[static_cast<size_t>(i)], region, m});
    }
  }
  const fs::path shards = o.out_dir / "shards";
  fs::create_directories(shards);
  internal::CheckRunOptions(o, regions);
  std::set<std::string> done;
  const bool pose_errors = o.observe == "depth";
  for (const auto& [key, row] : ReadShards(shards, pose_errors)) done.insert(key);
  int already = 0;
  for (const Item& item : items) already += done.count(item.key()) ? 1 : 0;

  std::ostream& progress = o.progress_out ? *o.progress_out : std::cerr;
  if (o.progress && o.progress_out && group.is_root()) {
    progress << "evaluate: " << items.size() << " runs (" << already << " done before), regions:";
    for (const auto& [cubes, side] : regions.items()) {
      progress << ' ' << cubes << " cubes " << (side.is_null() ? std::string("-") : std::to_string(side.get<double>()) + " m");
    }
    progress << '\n';
  }
  const int64_t bar_total = static_cast<int64_t>(items.size()) - already;
  rl::ProgressBar bar(progress, bar_total, o.progress && o.progress_out && group.is_root());
  const auto t0 = std::chrono::steady_clock::now();
  if (group.size() > 1) {
    // mpirun's ranks: rank r takes items r, r + n, ... (as worker r of n would), then rank 0
    // gathers every rank's shard. a failure on one rank stops them all, after the others finished
    // their share (which stays in their shards for the rerun)
    const int ranks = group.size();
    bool ok = true;
    try {
      RunWorker(items, done, o, group.rank(), group.size(), [&](int written) {
        if (group.is_root()) bar.update(std::min<int64_t>(static_cast<int64_t>(written) * ranks, bar_total), "runs (rank 0 x ranks)");
      });
    } catch (const std::exception& e) {
      std::fprintf(stderr, "evaluate rank %d: %s\n", group.rank(), e.what());
      ok = false;
    }
    if (!group.AllOk(ok)) {
      throw Error("evaluate: a rank failed (its message is above); rerun the same command to resume");
    }
    const fs::path mine = shards / ("worker-" + std::to_string(group.rank()) + ".csv");
    std::string text;
    if (fs::exists(mine)) {
      std::ifstream in(mine, std::ios::binary);
      text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::vector<std::string> gathered = group.GatherToRoot(text);
    if (!group.is_root()) return nlohmann::json{{"rank", group.rank()}, {"root", false}};
    // on rank 0's disk (the ranks may not share one); the same rows twice are the same row
    for (size_t r = 1; r < gathered.size(); ++r) {
      WriteTextFileAtomic(shards / ("gathered-rank-" + std::to_string(r) + ".csv"), gathered[r]);
    }
  } else if (o.jobs == 1) {
    RunWorker(items, done, o, 0, 1, [&](int written) { bar.update(written, "runs"); });
  } else {
    // worker processes, forked before this process has made any gl context or torch thread
    std::vector<pid_t> children;
    for (int k = 0; k < o.jobs; ++k) {
      const pid_t pid = fork();
      if (pid < 0) throw Error("evaluate: fork failed");
      if (pid == 0) {
        int code = 0;
        try {
          RunWorker(items, done, o, k, o.jobs);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "evaluate worker %d: %s\n", k, e.what());
          code = 1;
        }
        std::fflush(nullptr);
        _exit(code);
      }
      children.push_back(pid);
    }
    // the progress bar from the shards while the workers run
    size_t running = children.size();
    bool failed = false;
    while (running > 0) {
      for (pid_t& pid : children) {
        if (pid <= 0) continue;
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) {
          failed |= !WIFEXITED(status) || WEXITSTATUS(status) != 0;
          pid = 0;
          --running;
        }
      }
      int finished = 0;
      for (const auto& [key, row] : ReadShards(shards, pose_errors)) finished += done.count(key) ? 0 : 1;
      bar.update(finished, "runs");
      if (running > 0) std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    if (failed) throw Error("evaluate: a worker failed (its message is above); rerun the same command to resume");
  }
  bar.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // the merged table, in a fixed order whatever the workers did
  const std::map<std::string, EvaluateRow> all = ReadShards(shards, pose_errors);
  std::vector<EvaluateRow> rows;
  for (const Item& item : items) {
    const auto it = all.find(item.key());
    if (it == all.end()) throw Error("evaluate: no result for " + item.key() + "; rerun the same command to resume");
    rows.push_back(it->second);
  }
  std::ostringstream csv;
  csv << Header(pose_errors) << '\n';
  for (const EvaluateRow& r : rows) csv << RowLine(r, pose_errors) << '\n';
  WriteTextFileAtomic(o.out_dir / "results.csv", csv.str());

  nlohmann::json success = nlohmann::json::object(), intervals = nlohmann::json::object(),
                 pushes = nlohmann::json::object();
  std::vector<plot::Series> series;
  int mi = 0;
  for (const std::string& m : o.methods) {
    plot::Series s;
    s.label = m == "solver" ? "solver alone (ours)" : "solver + " + m + " pusher (ours)";
    s.colour = MethodColour(m);
    s.markers = true;
    for (int cubes : o.blocks) {
      int n = 0, ok = 0, push_sum = 0;
      for (const EvaluateRow& r : rows) {
        if (r.cubes != cubes || r.method != m) continue;
        ++n;
        ok += r.success ? 1 : 0;
        push_sum += r.success ? r.pushes : 0;
      }
      const Interval w = Wilson(ok, n);
      success[m][std::to_string(cubes)] = w.p;
      intervals[m][std::to_string(cubes)] = {w.lo, w.hi};
      pushes[m][std::to_string(cubes)] = ok > 0 ? static_cast<double>(push_sum) / ok : 0.0;
      s.x.push_back(cubes + 0.06 * (mi - (static_cast<double>(o.methods.size()) - 1) / 2));
      s.y.push_back(w.p);
      s.y_low.push_back(w.lo);
      s.y_high.push_back(w.hi);
    }
    series.push_back(s);
    ++mi;
  }
  plot::Series paper_solver{"solver alone (paper)", {}, {}, {}, {}, plot::Colour::kGrey};
  plot::Series paper_hybrid{"solver + pusher (paper)", {}, {}, {}, {}, plot::Colour::kBlack};
  for (const auto& [cubes, fig] : AuthorsFig9()) {
    paper_solver.x.push_back(cubes);
    paper_solver.y.push_back(fig.first / 100.0);
    paper_hybrid.x.push_back(cubes);
    paper_hybrid.y.push_back(fig.second / 100.0);
  }
  paper_solver.dashed = paper_hybrid.dashed = true;
  series.push_back(paper_solver);
  series.push_back(paper_hybrid);
  plot::Panel panel{"success ratio, " + o.generator + " scenes (" + std::to_string(o.scenes) +
                        " per count, 95 % wilson intervals)",
                    "cubes in the bin",
                    internal::ExecutionName(o) == "none" ? "success ratio (a plan found, not executed)"
                                                         : "success ratio (every cube on the plate)",
                    series};
  panel.x_lo = *std::min_element(o.blocks.begin(), o.blocks.end()) - 0.4;
  panel.x_hi = *std::max_element(o.blocks.begin(), o.blocks.end()) + 0.4;
  panel.y_lo = 0;
  panel.y_hi = 1.05;
  panel.legend_outside = true;
  plot::SavePng(o.out_dir / "success.png", {panel}, 1, 1200, 600);

  nlohmann::json summary;
  summary["success"] = success;
  summary["success_95ci"] = intervals;
  summary["mean_pushes_when_successful"] = pushes;
  summary["regions_m"] = regions;
  summary["generator"] = o.generator;
  summary["observe"] = o.observe;
  summary["execution"] = internal::ExecutionName(o);
  summary["success_means"] = internal::ExecutionName(o) == "none" ? "a plan found (not executed)"
                                                                  : "every cube on the plate in bullet";
  summary["tamp_config"] = o.tamp_config.empty() ? "tamp.json" : o.tamp_config.filename().string();
  summary["scenes"] = o.scenes;
  summary["blocks"] = o.blocks;
  summary["methods"] = o.methods;
  summary["budget_s"] = o.budget_s;
  summary["max_pushes"] = o.max_pushes;
  summary["seed"] = o.seed;
  summary["runs"] = rows.size();
  summary["runs_before_resume"] = already;
  summary["seconds"] = seconds;
  summary["jobs"] = o.jobs;
  summary["ranks"] = group.size();
  summary["root"] = true;
  double max_run_s = 0;
  for (const EvaluateRow& r : rows) max_run_s = std::max(max_run_s, r.seconds);
  summary["longest_run_s"] = max_run_s;
  // how the runs ended, per method: SOLVED, FAILED, TIMEOUT, PERCEPTION_FAILED or an execution
  // failure (slip, grasp_missed, unplanned_contact, ...)
  nlohmann::json statuses = nlohmann::json::object();
  for (const EvaluateRow& r : rows) {
    nlohmann::json& n = statuses[r.method][r.status];
    n = n.is_number() ? n.get<int>() + 1 : 1;
  }
  summary["statuses"] = statuses;
  summary["execution"] = internal::ExecutionName(o);
  // runs the budget's wall clock ended (status TIMEOUT) or with a push whose transit the wall-clock
  // safety cap cut: their results depend on the machine's load
  int wall_capped = 0, transit_capped = 0;
  for (const EvaluateRow& r : rows) {
    wall_capped += r.status == "TIMEOUT" || r.transit_wall_capped > 0 ? 1 : 0;
    transit_capped += r.transit_wall_capped > 0 ? 1 : 0;
  }
  summary["wall_capped_runs"] = wall_capped;
  summary["wall_capped_transit_runs"] = transit_capped;
  // the estimates' worst (0 with --observe truth) and the runs an incomplete estimate ended
  double max_pose_m = 0, max_rotation_rad = 0;
  int perception_failed = 0;
  for (const EvaluateRow& r : rows) {
    max_pose_m = std::max(max_pose_m, r.max_pose_error_m);
    max_rotation_rad = std::max(max_rotation_rad, r.max_rotation_error_rad);
    perception_failed += r.status == "PERCEPTION_FAILED" ? 1 : 0;
  }
  summary["max_pose_error_m"] = max_pose_m;
  summary["max_rotation_error_rad"] = max_rotation_rad;
  summary["perception_failed_runs"] = perception_failed;
  nlohmann::json paper = nlohmann::json::object();
  for (const auto& [cubes, fig] : AuthorsFig9()) paper[std::to_string(cubes)] = {{"solver", fig.first / 100.0}, {"hybrid", fig.second / 100.0}};
  summary["paper_fig9"] = paper;
  summary["files"] = {{"results", (o.out_dir / "results.csv").string()},
                      {"summary", (o.out_dir / "summary.json").string()},
                      {"plot", (o.out_dir / "success.png").string()}};
  WriteTextFileAtomic(o.out_dir / "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace pushtamp::hybrid
