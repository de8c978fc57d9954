#include "engine/execute/execute_config.h"

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::execute {

namespace {

Eigen::VectorXd PositiveNumbers(const JsonReader& r, const std::string& key) {
  const Eigen::VectorXd v = r.Numbers(key, 7);
  for (int i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0.0)) throw FieldError(r.source(), r.Child(key), "every entry must be > 0");
  }
  return v;
}

}  // namespace

const char* ToString(ExecutionMode mode) { return mode == ExecutionMode::kPhysical ? "physical" : "kinematic"; }

ExecutionMode ExecutionModeByName(const std::string& name) {
  if (name == "physical") return ExecutionMode::kPhysical;
  if (name == "kinematic") return ExecutionMode::kKinematic;
  throw Error("execution mode '" + name + "': choose physical or kinematic");
}

ExecuteConfig LoadExecuteConfig(const std::filesystem::path& robot_json, const std::filesystem::path& execute_json) {
  ExecuteConfig c;
  {
    const std::string source = robot_json.string();
    const nlohmann::json j = ParseJsonFile(source);
    const JsonReader r(j, "", source);
    const JsonReader limits = r.Object("limits");
    c.max_velocity_radps = PositiveNumbers(limits, "max_velocity_radps");
    c.max_acceleration_radps2 = PositiveNumbers(limits, "max_acceleration_radps2");
    c.max_torque_nm = PositiveNumbers(limits, "max_torque_nm");
    const JsonReader hand = r.Object("hand");
    c.grasp_force_n = hand.Positive("grasp_force_n");
    c.finger_speed_mps = hand.Positive("finger_speed_mps");
    c.max_opening_m = hand.Positive("max_opening_m");
    c.collision_force_threshold_n = r.Positive("collision_force_threshold_n");
  }
  const std::string source = execute_json.string();
  const nlohmann::json j = ParseJsonFile(source);
  const JsonReader r(j, "", source);
  auto fraction = [&](const std::string& key) {
    const double v = r.Positive(key);
    if (v > 1.0) throw FieldError(source, key, "must lie in (0, 1]");
    return v;
  };
  for (const char* key : {"mode", "push_mode"}) {
    try {
      (std::string(key) == "mode" ? c.mode : c.push_mode) = ExecutionModeByName(r.String(key));
    } catch (const Error& e) {
      throw FieldError(source, key, e.what());
    }
  }
  c.velocity_scale = fraction("velocity_scale");
  c.acceleration_scale = fraction("acceleration_scale");
  c.approach_velocity_scale = fraction("approach_velocity_scale");
  c.corner_blend_s = r.NonNegative("corner_blend_s");
  c.corner_deviation_rad = r.NonNegative("corner_deviation_rad");
  c.position_gain = fraction("position_gain");
  c.velocity_gain = fraction("velocity_gain");
  c.tracking_tolerance_rad = r.Positive("tracking_tolerance_rad");
  c.pad_friction = r.Positive("pad_friction");
  const long long iterations = r.Integer("solver_iterations");
  if (iterations < 1 || iterations > 1000) throw FieldError(source, "solver_iterations", "must lie in [1, 1000]");
  c.solver_iterations = static_cast<int>(iterations);
  c.grasp_gap_tolerance_m = r.Positive("grasp_gap_tolerance_m");
  c.grasp_close_timeout_s = r.Positive("grasp_close_timeout_s");
  c.slip_tolerance_m = r.Positive("slip_tolerance_m");
  c.slip_tolerance_rad = r.Positive("slip_tolerance_rad");
  c.drop_distance_m = r.Positive("drop_distance_m");
  c.neighbour_tolerance_m = r.Positive("neighbour_tolerance_m");
  c.neighbour_tolerance_rad = r.Positive("neighbour_tolerance_rad");
  c.settle_s = r.NonNegative("settle_s");
  // optional: files from before it keep loading (at rest)
  if (r.Has("scene_starts_at_rest")) c.scene_starts_at_rest = r.Bool("scene_starts_at_rest");
  return c;
}

const ExecuteConfig& DefaultExecuteConfig() {
  static const ExecuteConfig config = LoadExecuteConfig(AssetPath("config/robot.json"), AssetPath("config/execute.json"));
  return config;
}

}  // namespace pushtamp::execute
