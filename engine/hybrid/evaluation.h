#pragma once

// the paper's fig. 9 on our system (pushtamp evaluate): random cluttered scenes per cube count,
// the solver alone against the hybrid planner with each pusher, every method on the same scenes,
// success = every cube on the plate in bullet. work is spread over worker processes; each
// finished (scene, method) is appended to its worker's shard at once, so a killed run resumes
// where it stopped, losing only the scenes in flight.
#include <cstdint>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/common/step_status.h"
#include "engine/tamp/execution.h"

namespace pushtamp::hybrid {

struct EvaluateOptions {
  std::vector<int> blocks = {4, 5, 6, 7, 8};
  int scenes = 100;
  std::vector<std::string> methods = {"solver", "learned", "random", "heuristic"};
  std::string policy;        // "" = the shipped model
  double budget_s = 20.0;
  int max_pushes = 10;
  uint64_t seed = 0;
  int jobs = 1;              // worker processes
  // the scenes: "uniform" (placed apart in the smallest centred square from start_region_m up that
  // holds every seed's cubes), "dropped" (released one by one over the start_region_m square and
  // settled: engine/sim/dropped_scene.h), "cluster" (side by side, millimetre gaps) or "authors"
  // (the paper's fig. 9 scenes: spawned at once, overlapping, settled: engine/sim/authors_scene.h)
  std::string generator = "uniform";
  double start_region_m = 0.10;  // the authors' centred square
  double settle_s = 0.5;     // physics before the first solve (the authors' 0.5 s)
  // "physical" or "kinematic" (engine/execute); "": execute.json's mode; "none": not executed,
  // success is a plan found (the authors' criterion, ../shared/reference/pusher.md)
  std::string execution;
  std::filesystem::path tamp_config;  // the solver's settings; "" = assets/config/tamp.json
  // what the planner plans on: "truth" (the true scene) or "depth" (the scene estimated from noisy
  // depth renders of it, DepthEstimator; pushes and the execution run in the true scene)
  std::string observe = "truth";
  std::filesystem::path out_dir;
  // each scene as the runs got it (settled) in out_dir/scenes/<cubes>-<seed>.json, for
  // `pushtamp hybrid` to rerun one
  bool save_scenes = false;
  bool progress = true;
  std::ostream* progress_out = nullptr;
};

// one row of results.csv
struct EvaluateRow {
  uint64_t seed = 0;
  int cubes = 0;
  std::string method;
  bool success = false;
  int pushes = 0, invalid_pushes = 0, blocks_on_plate = 0;
  std::string status;  // the planner's (SOLVED, FAILED, TIMEOUT) or, when the execution failed, its failure
  int transit_wall_capped = 0;  // pushes whose transit the wall-clock safety cap cut (push.json)
  double seconds = 0.0;
  // the run's largest pose errors of an estimate against the truth: columns of a depth run only,
  // before seconds (a truth run's table is as it was before --observe)
  double max_pose_error_m = 0.0, max_rotation_error_rad = 0.0;
  // a depth run that ended PERCEPTION_FAILED: the planner's outcome, which names each cube missed
  // or seen that is not there (DescribeMisses; commas written as ';'). a depth row's column, before seconds
  std::string perception;
};

// the smallest centred square (start_region_m, +0.01, ...) in which the uniform generator places
// `cubes` cubes for every one of the seeds
double RegionFor(int cubes, const std::vector<uint64_t>& seeds, double start_region_m);

// the scene seed of scene i of a count
uint64_t SceneSeed(uint64_t seed, int cubes, int index);

// throws pushtamp::Error for bad options (naming them); returns the summary json
nlohmann::json Evaluate(const EvaluateOptions& options);

namespace internal {
// the options a folder's rows depend on, with the square used per cube count (regions_m: "6" ->
// 0.16, null for the cluster generator); the first run writes them to DIR/options.json and a rerun
// (a resume) must have the same, or it throws naming the file and the option ("options.json:
// region for 6 cubes was 0.16 m, this run would use 0.18 m"). a count new to the folder is added
nlohmann::json RunOptions(const EvaluateOptions& options, const nlohmann::json& regions);
void CheckRunOptions(const EvaluateOptions& options, const nlohmann::json& regions);
// the execution mode a run uses: --execution, else execute.json's
std::string ExecutionName(const EvaluateOptions& options);
// a row's status: PERCEPTION_FAILED, the execution's failure when it failed the run (slip,
// grasp_missed, ...: execute::ToString), else the planner's SOLVED / FAILED / TIMEOUT
std::string RunStatus(StepStatus status, bool perception_failed, const tamp::ExecutionResult* execution);
// one results.csv line, its header, and the complete rows of every shard in dir (keyed
// "cubes,seed,method"); pose_errors: the --observe depth columns
std::string RowLine(const EvaluateRow& r, bool pose_errors);
std::string Header(bool pose_errors);
std::map<std::string, EvaluateRow> ReadShards(const std::filesystem::path& dir, bool pose_errors);
}  // namespace internal

// the authors' fig. 9 (successes out of 100), for the plot and the summary
const std::map<int, std::pair<int, int>>& AuthorsFig9();

}  // namespace pushtamp::hybrid
