#include "engine/motion/motion_config.h"

#include <algorithm>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::motion {

const std::vector<std::string>& KnownPlanners() {
  static const std::vector<std::string> names = {"RRTConnect", "RRT", "RRTstar", "PRM", "PRMstar", "LazyPRM",
                                                 "KPIECE1", "BKPIECE1", "LBKPIECE1", "EST", "SBL", "BITstar"};
  return names;
}

MotionConfig LoadMotionConfig(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = ParseJsonFile(source);
  const JsonReader r(j, "", source);
  MotionConfig c;
  c.planner = r.String("planner");
  const auto& known = KnownPlanners();
  if (std::find(known.begin(), known.end(), c.planner) == known.end()) {
    std::string list;
    for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
    throw FieldError(source, "planner", "unknown planner '" + c.planner + "' (known: " + list + ")");
  }
  c.planner_range_rad = r.NonNegative("planner_range_rad");
  c.time_limit_s = r.Positive("time_limit_s");
  if (r.Has("max_validity_checks")) {
    c.max_validity_checks = r.Integer("max_validity_checks");
    if (c.max_validity_checks < 0) throw FieldError(source, "max_validity_checks", "must be >= 0");
  }
  c.validity_resolution_rad = r.Positive("validity_resolution_rad");
  c.simplify = r.Bool("simplify");
  c.seed = static_cast<std::uint32_t>(r.Integer("seed"));
  c.cartesian_step_m = r.Positive("cartesian_step_m");
  c.max_joint_jump_rad = r.Positive("max_joint_jump_rad");
  c.velocity_scale = r.Positive("velocity_scale");
  if (c.velocity_scale > 1.0) throw FieldError(source, "velocity_scale", "must be <= 1");
  const nlohmann::json& pairs = r.Array("extra_allowed_self_pairs");
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!pairs[i].is_array() || pairs[i].size() != 2 || !pairs[i][0].is_string() || !pairs[i][1].is_string()) {
      throw FieldError(source, "extra_allowed_self_pairs[" + std::to_string(i) + "]", "expected [\"link_a\", \"link_b\"]");
    }
    c.extra_allowed_self_pairs.emplace_back(pairs[i][0].get<std::string>(), pairs[i][1].get<std::string>());
  }
  return c;
}

MotionConfig DefaultMotionConfig() { return LoadMotionConfig(AssetPath("config/motion.json")); }

}  // namespace pushtamp::motion
