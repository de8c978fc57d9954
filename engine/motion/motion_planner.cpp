#include "engine/motion/motion_planner.h"

#include <chrono>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>

#include "engine/common/error.h"

namespace pushtamp::motion {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// a uniform sampler whose random numbers come from a fixed seed
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

ob::PlannerPtr MakePlanner(const std::string& name, const ob::SpaceInformationPtr& si, double range) {
  ob::PlannerPtr p;
  if (name == "RRTConnect") {
    auto rrt = std::make_shared<og::RRTConnect>(si);
    if (range > 0) rrt->setRange(range);
    p = rrt;
  } else if (name == "RRT") {
    auto rrt = std::make_shared<og::RRT>(si);
    if (range > 0) rrt->setRange(range);
    p = rrt;
  } else if (name == "RRTstar") {
    auto rrt = std::make_shared<og::RRTstar>(si);
    if (range > 0) rrt->setRange(range);
    p = rrt;
  } else if (name == "PRM") {
    p = std::make_shared<og::PRM>(si);
  } else if (name == "PRMstar") {
    p = std::make_shared<og::PRMstar>(si);
  } else if (name == "LazyPRM") {
    p = std::make_shared<og::LazyPRM>(si);
  } else if (name == "KPIECE1") {
    p = std::make_shared<og::KPIECE1>(si);
  } else if (name == "BKPIECE1") {
    p = std::make_shared<og::BKPIECE1>(si);
  } else if (name == "LBKPIECE1") {
    p = std::make_shared<og::LBKPIECE1>(si);
  } else if (name == "EST") {
    p = std::make_shared<og::EST>(si);
  } else if (name == "SBL") {
    p = std::make_shared<og::SBL>(si);
  } else if (name == "BITstar") {
    p = std::make_shared<og::BITstar>(si);
  } else {
    throw Error("motion: unknown planner '" + name + "'");
  }
  return p;
}

}  // namespace

MotionPlanner::MotionPlanner(RobotCollisionChecker& checker, const MotionConfig& config)
    : checker_(checker), config_(config) {
  // ompl logs every plan at info level; keep warnings and errors
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

MotionPlanner::~MotionPlanner() = default;

PlanResult MotionPlanner::Plan(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to) {
  return Plan(q_from, q_to, checker_.full_filter());
}

PlanResult MotionPlanner::Plan(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to,
                               const sim::CollisionFilter& filter) {
  const auto t0 = std::chrono::steady_clock::now();
  const long long checks0 = checker_.checks();
  PlanResult result;
  auto finish = [&](bool solved, std::string status) {
    result.solved = solved;
    result.status = std::move(status);
    result.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.collision_checks = checker_.checks() - checks0;
    return result;
  };
  if (!checker_.Valid(q_from, filter)) return finish(false, "the start configuration is in collision");
  if (!checker_.Valid(q_to, filter)) return finish(false, "the goal configuration is in collision");
  if (checker_.SegmentValid(q_from, q_to, config_.validity_resolution_rad, filter)) {
    result.path = {q_from, q_to};
    return finish(true, "direct");
  }

  const robot::RobotModel& model = checker_.model();
  const std::vector<int>& arm = model.arm;
  const int n = static_cast<int>(arm.size());
  const Eigen::VectorXd lo = model.tree.LowerLimits(), hi = model.tree.UpperLimits();
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (int i = 0; i < n; ++i) {
    bounds.setLow(i, lo[arm[i]]);
    bounds.setHigh(i, hi[arm[i]]);
  }
  space->setBounds(bounds);
  const std::uint32_t seed = config_.seed;
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });

  auto to_full = [&](const ob::State* state) {
    const auto* v = state->as<ob::RealVectorStateSpace::StateType>();
    Eigen::VectorXd q = q_from;
    for (int i = 0; i < n; ++i) q[arm[i]] = v->values[i];
    return q;
  };
  og::SimpleSetup setup(space);
  long long budget_checks = 0;
  setup.setStateValidityChecker([&](const ob::State* s) {
    ++budget_checks;
    return checker_.Valid(to_full(s), filter);
  });
  setup.getSpaceInformation()->setStateValidityCheckingResolution(config_.validity_resolution_rad /
                                                                  space->getMaximumExtent());
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < n; ++i) {
    start[i] = q_from[arm[i]];
    goal[i] = q_to[arm[i]];
  }
  setup.setStartAndGoalStates(start, goal);
  setup.setPlanner(MakePlanner(config_.planner, setup.getSpaceInformation(), config_.planner_range_rad));
  // stop on the check budget (deterministic) or the time cap, whichever comes first
  const long long max_checks = config_.max_validity_checks;
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(config_.time_limit_s));
  bool capped = false;
  const ob::PlannerTerminationCondition ptc([&] {
    if (max_checks > 0 && budget_checks >= max_checks) return true;
    if (std::chrono::steady_clock::now() >= deadline) capped = true;
    return capped;
  });
  const ob::PlannerStatus status = setup.solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.hit_time_limit = capped;
    if (capped) {
      return finish(false, std::string("no path within the time cap of ") + std::to_string(config_.time_limit_s) +
                               " s (" + status.asString() + ")");
    }
    return finish(false, "no path within " + std::to_string(max_checks) + " validity checks (" + status.asString() + ")");
  }
  og::PathGeometric path = setup.getSolutionPath();
  if (config_.simplify) {
    SeededSimplifier simplifier(setup.getSpaceInformation(), seed);
    simplifier.simplifyMax(path);
  }
  for (const ob::State* s : path.getStates()) result.path.push_back(to_full(s));
  return finish(true, "planned");
}

}  // namespace pushtamp::motion
