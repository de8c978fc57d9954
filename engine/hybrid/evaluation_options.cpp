// the options a folder of evaluate's rows depends on (options.json): written by the first run,
// checked by every resume
#include "engine/hybrid/evaluation.h"

#include <cmath>
#include <fstream>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/distributed/group.h"
#include "engine/execute/execute_config.h"
#include "engine/perception/cube_estimator.h"

namespace pushtamp::hybrid {

namespace fs = std::filesystem;

namespace internal {

nlohmann::json RunOptions(const EvaluateOptions& o, const nlohmann::json& regions) {
  nlohmann::json j = {{"generator", o.generator}, {"policy", o.policy}, {"budget_s", o.budget_s},
                      {"max_pushes", o.max_pushes}, {"regions_m", regions}, {"settle_s", o.settle_s},
                      {"observe", o.observe}, {"execution", ExecutionName(o)}};
  // the solver's settings as read (a rerun with an edited file is another run)
  if (!o.tamp_config.empty()) {
    j["tamp_config"] = o.tamp_config.filename().string();
    j["tamp_settings"] = nlohmann::json::parse(ReadTextFile(o.tamp_config));
  }
  // planning on depth estimates, the solver keeps this much more clear (hybrid_world.h), the
  // estimator looks for cube tops at this many heights (1: the floor's cubes only, before stacked
  // cubes were looked for) and the lift rule's gap grows by this much (named after observe so that
  // a resume with another observe is refused for that first, the keys being checked in order)
  if (o.observe == "depth") {
    const perception::CubeEstimatorConfig estimator = perception::DefaultCubeEstimatorConfig();
    j["planning_clearance_m"] = estimator.planning_clearance_m;
    j["observe_lift_press_clearance_m"] = estimator.lift_press_clearance_m;
    j["observe_max_levels"] = estimator.max_levels;
  }
  return j;
}

std::string ExecutionName(const EvaluateOptions& o) {
  return o.execution.empty() ? execute::ToString(execute::DefaultExecuteConfig().mode) : o.execution;
}

namespace {

std::string Metres(const nlohmann::json& side) {
  if (!side.is_number()) return side.dump();
  std::ostringstream s;
  s << side.get<double>() << " m";
  return s.str();
}

}  // namespace

void CheckRunOptions(const EvaluateOptions& o, const nlohmann::json& regions) {
  // rows in the shards are keyed by (cubes, seed, method) alone: a rerun with other options into
  // the same folder would mix two runs' results in one table. the scenes of a count depend on its
  // square too, which the uniform generator draws from every seed of the run (--scenes): the
  // squares used are kept per count, and a rerun that would use another is refused
  const fs::path path = o.out_dir / "options.json";
  nlohmann::json mine = RunOptions(o, regions);
  if (fs::exists(path)) {
    nlohmann::json theirs;
    try {
      std::ifstream in(path);
      theirs = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw FileError(path.string(), std::string("not a json object of run options: ") + e.what());
    }
    if (!theirs.is_object()) throw FileError(path.string(), "not a json object of run options");
    for (const auto& [key, value] : mine.items()) {
      if (key == "regions_m" && theirs.contains(key) && theirs[key].is_object()) continue;
      // folders from before the physical execution ran kinematically
      if (key == "execution" && !theirs.contains(key) && value == "kinematic") continue;
      // a folder from before --observe planned on the truth
      if (key == "observe" && !theirs.contains(key) && value == "truth") continue;
      if (!theirs.contains(key) || theirs[key] != value) {
        throw FileError(path.string(), "this folder holds a run with another " + key + " (" +
                                           (theirs.contains(key) ? theirs[key].dump() : "none") + ", now " +
                                           value.dump() + "): give another --out, or remove the folder");
      }
    }
    // a folder planned with a solver file resumes only with the same file's settings
    for (const char* key : {"tamp_config", "tamp_settings"}) {
      if (theirs.contains(key) && !mine.contains(key)) {
        throw FileError(path.string(), std::string("this folder holds a run with another ") + key + " (" +
                                           theirs[key].dump() + ", now assets/config/tamp.json): give another --out, " +
                                           "or remove the folder");
      }
    }
    // a count run before keeps its square; a count new to the folder adds its own
    nlohmann::json& kept = theirs["regions_m"];
    bool added = false;
    for (const auto& [cubes, side] : regions.items()) {
      if (!kept.contains(cubes)) {
        kept[cubes] = side;
        added = true;
        continue;
      }
      const nlohmann::json& was = kept[cubes];
      const bool same = was.is_number() && side.is_number() ? std::abs(was.get<double>() - side.get<double>()) < 1e-12
                                                           : was == side;
      if (!same) {
        throw FileError(path.string(), "region for " + cubes + " cubes was " + Metres(was) + ", this run would use " +
                                           Metres(side) + " (the uniform square holds every seed of --scenes): " +
                                           "give another --out, or rerun with the folder's --scenes");
      }
    }
    if (added && distributed::Group::World().is_root()) WriteTextFileAtomic(path, theirs.dump(2) + "\n");
    return;
  }
  if (distributed::Group::World().is_root()) WriteTextFileAtomic(path, mine.dump(2) + "\n");
}

}  // namespace internal

}  // namespace pushtamp::hybrid
