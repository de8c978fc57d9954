#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pushtamp::motion {

// motion planning settings; assets/config/motion.json holds the defaults
struct MotionConfig {
  std::string planner = "RRTConnect";  // any name of KnownPlanners()
  double planner_range_rad = 0.0;      // 0 = the planner's own default
  double time_limit_s = 2.0;            // a cap: a plan cut by it has PlanResult::hit_time_limit set
  // ompl stops after this many state validity checks (a deterministic budget: the same inputs give
  // the same answer at any load); 0: no budget, only the time limit (not reproducible under load)
  long long max_validity_checks = 0;
  double validity_resolution_rad = 0.02;  // joint-space distance between collision checks on an edge
  bool simplify = true;
  std::uint32_t seed = 1;  // every plan with the same inputs and seed is the same
  double cartesian_step_m = 0.005;     // ik samples along straight tool lines
  double max_joint_jump_rad = 0.12;    // largest joint change between two samples
  double velocity_scale = 0.5;         // fraction of the joint velocity limits used
  std::vector<std::pair<std::string, std::string>> extra_allowed_self_pairs;
};

MotionConfig LoadMotionConfig(const std::filesystem::path& path);
MotionConfig DefaultMotionConfig();

// names accepted in MotionConfig::planner
const std::vector<std::string>& KnownPlanners();

}  // namespace pushtamp::motion
