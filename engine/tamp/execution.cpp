#include "engine/tamp/execution.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/execute/physical_arm.h"
#include "engine/motion/robot_collision_checker.h"
#include "engine/sim/world.h"

namespace pushtamp::tamp {

namespace {

// the cubes of scene_after resting on the plate (footprint on it, lying on its top); each other
// cube is a problem
void CountOnPlate(const scene::Box& plate, ExecutionResult& out) {
  const double z_on_plate = plate.p_WB.z() + plate.size_m.z() / 2.0;
  for (const scene::Box& b : out.scene_after.blocks) {
    const bool on = scene::FootprintOnPlate(b, plate, 0.002) && std::abs(b.p_WB.z() - z_on_plate - b.size_m.z() / 2.0) < 0.005;
    if (on) {
      ++out.blocks_on_plate;
    } else {
      out.problems.push_back(b.name + " is not on the plate");
    }
  }
}

}  // namespace

std::string ExecutionResult::status() const {
  if (!failures.empty()) return execute::ToString(failures.front().kind);
  if (!problems.empty() && problems.front() == "the plan is not solved") return "not_solved";
  if (!all_on_plate() || !problems.empty()) return "not_on_plate";
  return "success";
}

namespace internal {

// the kinematic execution (execute.json "mode": "kinematic"): the links are placed sample by
// sample, a pick attaches the cube to the hand where the plan's grasp has it, contacts up to
// 2 mm deep are not counted
ExecutionResult ExecuteKinematic(const robot::RobotModel& model, const scene::Scene& scene, const SolveResult& plan,
                                 const motion::MotionConfig& motion, double trace_rate_hz) {
  constexpr double check_resolution_rad = 0.02, penetration_tolerance_m = 0.002;
  constexpr double grasp_tolerance_m = 0.004, grasp_tolerance_rad = 0.04;
  ExecutionResult out;
  out.scene_after = scene;
  if (!plan.solved()) {
    out.problems.push_back("the plan is not solved");
    return out;
  }
  sim::World world(scene, &model.tree);
  const Eigen::VectorXd home = plan.home.size() ? plan.home : model.FullPositions(
      Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7), scene.robot.finger_m);
  world.SetRobotPositions(home);
  std::optional<execute::TraceRecorder> trace;
  int action = -1;
  if (trace_rate_hz > 0.0) {
    trace.emplace(trace_rate_hz, scene);
    trace->Sample(world, "start", action);
  }
  motion::RobotCollisionChecker checker(model, world, motion, home);
  sim::CollisionFilter filter = checker.full_filter();
  filter.max_distance_m = -penetration_tolerance_m;
  Eigen::VectorXd q = home;
  auto go = [&](const std::vector<Eigen::VectorXd>& path, bool reversed, const std::string& what) {
    std::vector<Eigen::VectorXd> p = path;
    if (reversed) std::reverse(p.begin(), p.end());
    if (p.empty()) return;
    if ((p.front() - q).cwiseAbs().maxCoeff() > 1e-6) {
      out.problems.push_back(what + ": starts away from the robot's configuration");
    }
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      const double d = (p[i + 1] - p[i]).cwiseAbs().maxCoeff();
      const int n = std::max(1, static_cast<int>(std::ceil(d / check_resolution_rad)));
      for (int k = 1; k <= n; ++k) {
        q = p[i] + (p[i + 1] - p[i]) * (static_cast<double>(k) / n);
        world.SetRobotPositions(q);
        if (world.RobotInCollision(filter)) {
          if (out.collisions == 0) {
            const auto contacts = world.RobotContacts(filter);
            std::string who = contacts.empty() ? "self" : contacts[0].body_a + " / " + contacts[0].body_b;
            out.problems.push_back(what + ": collision (" + who + ")");
            out.failures.push_back({execute::Failure::kUnplannedContact, what + ": " + who, world.time_s()});
            if (trace) trace->SampleNow(world, what, action);
          }
          ++out.collisions;
        }
        world.Step(1);
        if (trace) trace->Sample(world, what, action);
      }
    }
  };
  for (const PlanStep& s : plan.steps) {
    ++action;
    const std::string tag = s.action + " " + s.block;
    go(s.to, false, tag + " to");
    go(s.approach, false, tag + " approach");
    if (s.action == "pick") {
      // the block must be where the plan's grasp has it in the tool frame: one moved since the
      // plan is not glued to the hand at a distance
      const Eigen::Isometry3d X_WT = model.tree.LinkPose(q, model.tool);
      const Eigen::Isometry3d X_TB = X_WT.inverse() * world.BodyPose(s.block);
      const double off_m = (X_TB.translation() - s.X_TB.translation()).norm();
      const double off_rad = Eigen::AngleAxisd(s.X_TB.rotation().transpose() * X_TB.rotation()).angle();
      if (off_m > grasp_tolerance_m || off_rad > grasp_tolerance_rad) {
        char what[96];
        std::snprintf(what, sizeof what, ": the block is %.0f mm and %.3f rad from the planned grasp", off_m * 1000.0, off_rad);
        out.problems.push_back(tag + what);
        out.failures.push_back({execute::Failure::kGraspMissed, tag + what, world.time_s()});
        if (trace) trace->SampleNow(world, tag + " grasp", action);
      } else {
        world.Attach(s.block, model.tool_link, X_TB);
      }
    } else if (world.IsAttached(s.block)) {
      world.Detach(s.block);
    } else {
      out.problems.push_back(tag + ": the block is not held");
    }
    go(LiftPath(s), false, tag + (s.action == "pick" ? " lift" : " retreat"));
    go(s.back, true, tag + " back");
  }
  action = -1;
  if (trace) {
    world.Settle(2.0, sim::kSettleSpeedTolerance_mps, [&] { trace->Sample(world, "settle", action); });
    out.trace = trace->Finish(world, out.failures);
  } else {
    world.Settle(2.0);
  }
  out.simulated_s = world.time_s();
  world.ReadBack(out.scene_after);
  CountOnPlate(scene.plate, out);
  return out;
}

}  // namespace internal

ExecutionResult ExecutePlan(const robot::RobotModel& model, const scene::Scene& scene, const SolveResult& plan,
                            const motion::MotionConfig& motion, const execute::ExecuteConfig& config) {
  if (config.mode == execute::ExecutionMode::kKinematic) {
    return internal::ExecuteKinematic(model, scene, plan, motion, config.trace_rate_hz);
  }
  return internal::ExecutePhysical(model, scene, plan, config);
}

namespace internal {

ExecutionResult ExecutePhysical(const robot::RobotModel& model, const scene::Scene& scene, const SolveResult& plan,
                                const execute::ExecuteConfig& config) {
  ExecutionResult out;
  out.scene_after = scene;
  if (!plan.solved()) {
    out.problems.push_back("the plan is not solved");
    return out;
  }
  const Eigen::VectorXd home = plan.home.size() ? plan.home : model.FullPositions(
      Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7), scene.robot.finger_m);
  // a settled scene starts asleep in bullet: what the robot touches wakes, the rest stays exactly
  // where it is (awake, resting cubes creep in bullet: execute.json's scene_starts_at_rest)
  sim::WorldOptions options;
  options.start_asleep = config.scene_starts_at_rest;
  execute::PhysicalArm arm(model, scene, config, home, options);
  if (config.trace_rate_hz > 0.0) arm.StartTrace(config.trace_rate_hz);
  auto reversed = [](std::vector<Eigen::VectorXd> p) {
    std::reverse(p.begin(), p.end());
    return p;
  };
  // the straight approaches near the cubes run slower than the transits above them
  const double near = config.approach_velocity_scale;
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const PlanStep& s = plan.steps[i];
    const std::string tag = s.action + " " + s.block;
    arm.set_trace_action(static_cast<int>(i));
    arm.set_target(s.block);
    arm.WatchNeighbours();
    if (s.action == "pick") {
      // open to the planned width on the way (the hand may have closed on the last cube)
      arm.Release(s.finger_m, tag + " open");
      arm.Move(s.to, tag + " to");
      arm.Move(s.approach, tag + " approach", near);
      arm.Grasp(s.block, tag + " grasp");
      arm.Move(LiftPath(s), tag + " lift", near);
      arm.Move(reversed(s.back), tag + " carry");
    } else {
      if (arm.held() != s.block && !arm.failed()) out.problems.push_back(tag + ": the block is not held");
      arm.Move(s.to, tag + " carry");
      arm.set_placing(true);
      arm.Move(s.approach, tag + " lower", near);
      arm.Release(s.finger_m, tag + " release");
      arm.set_placing(false);
      arm.Move(reversed(s.approach), tag + " retreat", near);
      arm.Move(reversed(s.back), tag + " back");
    }
    if (!arm.failed()) arm.CheckNeighbours(tag);
    if (arm.failed() || !out.problems.empty()) break;
  }
  arm.Settle();
  out.trace = arm.TakeTrace();
  out.simulated_s = arm.simulated_s();
  out.steps = arm.steps();
  out.max_tracking_error_rad = arm.max_tracking_error_rad();
  out.max_torque_fraction = arm.max_torque_fraction();
  out.failures = arm.failures();
  for (const execute::FailureEvent& f : out.failures) {
    out.problems.insert(out.problems.begin(), std::string(execute::ToString(f.kind)) + ": " + f.what);
    if (f.kind == execute::Failure::kUnplannedContact) ++out.collisions;
  }
  arm.ReadBack(out.scene_after);
  CountOnPlate(scene.plate, out);
  return out;
}

}  // namespace internal

}  // namespace pushtamp::tamp
