#include "engine/tamp/tamp_config.h"

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/pddl/search.h"

namespace pushtamp::tamp {

Algorithm AlgorithmByName(const std::string& name) {
  if (name == "adaptive") return Algorithm::kAdaptive;
  if (name == "incremental") return Algorithm::kIncremental;
  throw Error("tamp: unknown algorithm '" + name + "' (expected adaptive or incremental)");
}

const char* ToString(Algorithm a) { return a == Algorithm::kAdaptive ? "adaptive" : "incremental"; }

TampConfig LoadTampConfig(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = ParseJsonFile(source);
  const JsonReader r(j, "", source);
  TampConfig c;
  c.algorithm = r.String("algorithm");
  try {
    AlgorithmByName(c.algorithm);
  } catch (const Error& e) {
    throw FieldError(source, "algorithm", e.what());
  }
  c.time_limit_s = r.Positive("time_limit_s");
  c.search = r.String("search");
  try {
    pddl::SearchOptionsByName(c.search);
  } catch (const std::exception& e) {
    throw FieldError(source, "search", e.what());
  }
  c.search_sample_ratio = r.Positive("search_sample_ratio");
  c.initial_complexity = static_cast<int>(r.Integer("initial_complexity"));
  if (c.initial_complexity < 0) throw FieldError(source, "initial_complexity", "must be >= 0");
  const nlohmann::json& eager = r.Array("eager_streams");
  for (size_t i = 0; i < eager.size(); ++i) {
    if (!eager[i].is_string()) throw FieldError(source, "eager_streams[" + std::to_string(i) + "]", "expected a string");
    c.eager_streams.push_back(eager[i].get<std::string>());
  }
  c.negate_tests = r.Bool("negate_tests");
  c.finger_margin_m = r.NonNegative("finger_margin_m");
  c.tcp_above_centre_m = r.Number("tcp_above_centre_m");
  c.approach_height_m = r.Positive("approach_height_m");
  // a clearance may be negative down to -2 cm: the footprints may then overlap that much (the
  // authors' solver counted a contact only beyond 1 cm of penetration, tamp-authors.json)
  auto clearance = [&](const std::string& key) {
    const double v = r.Number(key);
    if (!(v >= -0.02)) throw FieldError(source, key, "must be >= -0.02 (a penetration allowance of at most 2 cm)");
    return v;
  };
  c.finger_clearance_m = clearance("finger_clearance_m");
  c.obstacle_height_m = r.Positive("obstacle_height_m");
  c.placement_pitch_m = r.Numbers("placement_pitch_m", 2);
  if ((c.placement_pitch_m.array() <= 0).any()) throw FieldError(source, "placement_pitch_m", "must be positive");
  c.placement_all_slots = r.Bool("placement_all_slots");
  c.placement_drop_m = r.NonNegative("placement_drop_m");
  c.placement_margin_m = r.NonNegative("placement_margin_m");
  auto numbers = [&](const std::string& key) {
    const nlohmann::json& a = r.Array(key);
    if (a.empty()) throw FieldError(source, key, "expected at least one number");
    std::vector<double> out;
    for (size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_number()) throw FieldError(source, key + "[" + std::to_string(i) + "]", "expected a number");
      out.push_back(a[i].get<double>());
    }
    return out;
  };
  c.grasp_offsets_m = numbers("grasp_offsets_m");
  c.grasp_yaw_offsets_rad = numbers("grasp_yaw_offsets_rad");
  c.grasp_prune_dominated = r.Bool("grasp_prune_dominated");
  c.grasp_sweep_clearance_m = clearance("grasp_sweep_clearance_m");
  c.min_pad_overlap_m = r.NonNegative("min_pad_overlap_m");
  // optional: files from before tilted cubes keep loading
  if (r.Has("max_grasp_tilt_rad")) c.max_grasp_tilt_rad = r.NonNegative("max_grasp_tilt_rad");
  // optional: files from before the lift rule keep loading (with the defaults above)
  if (r.Has("lift_press_gap_m")) c.lift_press_gap_m = r.NonNegative("lift_press_gap_m");
  if (r.Has("peel_distance_m")) c.peel_distance_m = r.NonNegative("peel_distance_m");
  if (c.lift_press_gap_m > 0.0 && c.peel_distance_m > 0.0 && c.peel_distance_m <= c.lift_press_gap_m) {
    throw FieldError(source, "peel_distance_m", "must exceed lift_press_gap_m (a peel must open the gap the lift needs)");
  }
  // optional: files from before the support test keep loading (with the defaults above)
  if (r.Has("support_test")) c.support_test = r.Bool("support_test");
  if (r.Has("support_margin_m")) c.support_margin_m = r.NonNegative("support_margin_m");
  c.ik_attempts = static_cast<int>(r.Integer("ik_attempts"));
  if (c.ik_attempts < 1) throw FieldError(source, "ik_attempts", "must be >= 1");
  c.ik_seed = static_cast<unsigned>(r.Integer("ik_seed"));
  c.ik_solutions = static_cast<int>(r.Integer("ik_solutions"));
  if (c.ik_solutions < 1) throw FieldError(source, "ik_solutions", "must be >= 1");
  c.ik_distinct_rad = r.Positive("ik_distinct_rad");
  c.cartesian_step_m = r.Positive("cartesian_step_m");
  c.motion_resolution_rad = r.Positive("motion_resolution_rad");
  c.motion_max_checks = r.Integer("motion_max_checks");
  if (c.motion_max_checks < 1) throw FieldError(source, "motion_max_checks", "must be >= 1");
  c.motion_avoid_cubes = r.Bool("motion_avoid_cubes");
  c.trajectory_check_resolution_rad = r.Positive("trajectory_check_resolution_rad");
  c.trajectory_margin_m = clearance("trajectory_margin_m");
  return c;
}

TampConfig DefaultTampConfig() { return LoadTampConfig(AssetPath("config/tamp.json")); }
TampConfig ReferenceTampConfig() { return LoadTampConfig(AssetPath("config/tamp-reference.json")); }

}  // namespace pushtamp::tamp
